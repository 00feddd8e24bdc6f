#include <stride/apps/plot_script.hpp>

#include <cstdlib>
#include <iostream>

#include <stride/platform/process.hpp>
#include <stride/platform/resources.hpp>

namespace stride::apps {

namespace fs = std::filesystem;

bool plot_with_script(const std::string& label, const std::string& script, const fs::path& dir,
                      const std::vector<std::string>& plots) {
  std::error_code ec;
  for (const std::string& file : plots) fs::remove(dir / file, ec);
  const char* python = std::getenv("STRIDE_PYTHON");
  const std::vector<std::string> command = {python && *python ? python : "/usr/bin/python3",
                                            (platform::resource_folder("tools") / script).string(), dir.string()};
  const char* hint = "; needs python3-matplotlib at /usr/bin/python3, or STRIDE_PYTHON";
  platform::ProcessResult result;
  try {
    result = platform::run_process(command);
  } catch (const std::runtime_error& e) {
    std::cerr << label << ": plotting failed: " << e.what() << hint << '\n';
    return false;
  }
  std::cerr << result.output;  // the script's own messages, if any
  if (!result.succeeded()) {
    std::cerr << label << ": plotting failed: " << platform::command_line(command) << " "
              << (result.signal ? "was killed by signal " + std::to_string(result.signal)
                                : "exited with status " + std::to_string(result.exit_status))
              << hint << '\n';
    return false;
  }
  std::string written;
  for (const std::string& file : plots) {
    if (!fs::is_regular_file(dir / file, ec)) {
      std::cerr << label << ": plotting failed: tools/" << script << " did not write " << (dir / file).string() << '\n';
      return false;
    }
    written += (written.empty() ? "" : ", ") + (dir / file).string();
  }
  std::cout << "  wrote " << written << '\n';
  return true;
}

}  // namespace stride::apps
