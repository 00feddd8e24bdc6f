#include <stride/platform/output_folder.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace stride::platform {

void prepare_output_folder(const std::filesystem::path& dir) {
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error("cannot write to output folder " + dir.string() + ": " + why);
  };
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) fail(ec.message());
  if (!std::filesystem::is_directory(dir, ec)) fail("not a folder");
  const std::filesystem::path probe = dir / (".stride-write-test-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) fail(std::strerror(errno));
  ::close(fd);
  std::filesystem::remove(probe, ec);
}

}  // namespace stride::platform
