#include <stride/apps/mpi_ranks.hpp>

#include <cstdlib>
#include <stdexcept>

// The C API only: OpenMPI's mpi.h otherwise pulls in its C++ bindings (another library). Called
// by its profiling names PMPI_*: Ipopt's sequential MUMPS (libdmumps_seq) exports stubs named
// MPI_Init, MPI_Comm_rank and MPI_Finalize that the dynamic linker binds first, so MPI_Init would
// do nothing and MPI_Comm_size then aborts.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

namespace stride::apps {

MpiRanks::MpiRanks() {
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE") && !std::getenv("PMIX_RANK")) return;
  if (PMPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("PMPI_Init failed");
  initialised_ = true;
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  PMPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiRanks::~MpiRanks() {
  if (initialised_) PMPI_Finalize();
}

std::vector<std::string> MpiRanks::gather(const std::string& text) const {
  if (size_ == 1) return {text};
  constexpr int kLengthTag = 1, kTextTag = 2;
  if (!root()) {
    const long long length = static_cast<long long>(text.size());
    PMPI_Send(&length, 1, MPI_LONG_LONG, 0, kLengthTag, MPI_COMM_WORLD);
    PMPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTextTag, MPI_COMM_WORLD);
    return {};
  }
  std::vector<std::string> texts(static_cast<std::size_t>(size_));
  texts[0] = text;
  for (int r = 1; r < size_; ++r) {
    long long length = 0;
    PMPI_Recv(&length, 1, MPI_LONG_LONG, r, kLengthTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::string& received = texts[static_cast<std::size_t>(r)];
    received.resize(static_cast<std::size_t>(length));
    PMPI_Recv(received.data(), static_cast<int>(length), MPI_CHAR, r, kTextTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
  return texts;
}

bool MpiRanks::broadcast(bool flag) const {
  if (size_ == 1) return flag;
  int value = flag ? 1 : 0;
  PMPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value != 0;
}

}  // namespace stride::apps
