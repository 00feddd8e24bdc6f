#pragma once
// The MPI ranks of a program started by `mpirun -n K` (Debian's OpenMPI): which rank this is,
// and text gathered on rank 0. Started any other way, the program is rank 0 of 1 and MPI is never
// initialised (so a plain `stride sweep` needs no MPI runtime).
#include <string>
#include <vector>

namespace stride::apps {

class MpiRanks {
 public:
  /// Initialises MPI if the environment shows an MPI launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE or
  /// PMIX_RANK); finalises it on destruction.
  MpiRanks();
  ~MpiRanks();
  MpiRanks(const MpiRanks&) = delete;
  MpiRanks& operator=(const MpiRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  /// Rank 0 gets every rank's text (index = rank); the others get an empty vector.
  std::vector<std::string> gather(const std::string& text) const;
  /// Rank 0's flag on every rank.
  bool broadcast(bool flag) const;

 private:
  bool initialised_ = false;
  int rank_ = 0, size_ = 1;
};

}  // namespace stride::apps
