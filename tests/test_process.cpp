// platform/: programs started without a shell (arguments reach them byte for byte, failures are
// named), the output folder check, and the build's identity.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <stride/platform/build_info.hpp>
#include <stride/platform/output_folder.hpp>
#include <stride/platform/process.hpp>
#include "test_support.hpp"

namespace stride::platform {
namespace {

namespace fs = std::filesystem;

TEST(Process, ArgumentsReachTheProgramUninterpreted) {
  const std::string hostile = "a'; touch INJECTED; echo '$(id) `id` \"b\" * ~ ;|&";
  const ProcessResult r = run_process({"printf", "[%s][%s]", hostile, ""});
  EXPECT_TRUE(r.succeeded());
  EXPECT_EQ(r.output, "[" + hostile + "][]");
  EXPECT_FALSE(fs::exists("INJECTED"));
}

TEST(Process, ExitStatusAndBothOutputStreams) {
  const ProcessResult r = run_process({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(r.exit_status, 3);
  EXPECT_EQ(r.signal, 0);
  EXPECT_FALSE(r.succeeded());
  EXPECT_NE(r.output.find("out\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("err\n"), std::string::npos) << r.output;
}

TEST(Process, ASignalIsReportedAsSuch) {
  const ProcessResult r = run_process({"sh", "-c", "kill -TERM $$"});
  EXPECT_EQ(r.exit_status, -1);
  EXPECT_EQ(r.signal, SIGTERM);
  EXPECT_FALSE(r.succeeded());
}

TEST(Process, AMissingProgramIsNamed) {
  const std::string m = testing::message_of([] { (void)run_process({"/nonexistent/program", "x y"}); });
  EXPECT_NE(m.find("cannot start /nonexistent/program 'x y': posix_spawnp: No such file or directory"), std::string::npos)
      << m;
  const std::string empty = testing::message_of([] { (void)run_process({}); });
  EXPECT_NE(empty.find("no program"), std::string::npos) << empty;
}

TEST(Process, CommandLineQuotesWhatAShellWouldInterpret) {
  EXPECT_EQ(command_line({"/usr/bin/python3", "tools/plot.py", "runs/it's here", ""}),
            "/usr/bin/python3 tools/plot.py 'runs/it'\\''s here' ''");
}

TEST(OutputFolder, CreatedCheckedAndNamedWhenUnwritable) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("stride-out-" + std::to_string(::getpid())) / "a" / "b";
  prepare_output_folder(dir);
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_TRUE(fs::is_empty(dir));  // the probe file is gone
  const std::string proc = testing::message_of([] { prepare_output_folder("/proc/stride-out"); });
  EXPECT_EQ(proc.rfind("cannot write to output folder /proc/stride-out: ", 0), 0u) << proc;
  const fs::path file = dir / "file";
  std::ofstream(file) << "x";
  const std::string not_folder = testing::message_of([&] { prepare_output_folder(file); });
  EXPECT_EQ(not_folder.rfind("cannot write to output folder " + file.string() + ": ", 0), 0u) << not_folder;
  fs::remove_all(dir.parent_path().parent_path());
}

TEST(BuildInfo, VersionCommitAndBuildType) {
  const BuildInfo& b = build_info();
  EXPECT_FALSE(b.version.empty());
  EXPECT_EQ(std::count(b.version.begin(), b.version.end(), '.'), 2) << b.version;  // semantic
  EXPECT_FALSE(b.commit.empty());
  EXPECT_FALSE(b.build_type.empty());
  EXPECT_EQ(version_line(), "stride " + b.version + " (commit " + b.commit + ", " + b.build_type + ")");
  const std::string t = utc_timestamp();
  ASSERT_EQ(t.size(), 20u) << t;
  EXPECT_EQ(t[4], '-');
  EXPECT_EQ(t[10], 'T');
  EXPECT_EQ(t[19], 'Z');
}

}  // namespace
}  // namespace stride::platform
