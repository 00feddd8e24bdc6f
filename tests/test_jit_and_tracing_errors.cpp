// The JIT's cache and failure paths, and the guards that catch a model function writing past
// its outputs or leaving one unassigned.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cstdlib>
#include <optional>
#include <filesystem>
#include <string>
#include <string_view>
#include <unistd.h>
#include <vector>

#include <stride/codegen/jit.hpp>
#include <stride/platform/stopwatch.hpp>
#include <stride/models/cart_pole.hpp>
#include <stride/catalogue/standard_problems.hpp>
#include <stride/ocp/model_functions.hpp>
#include <stride/solvers/ipopt/ipopt_solver.hpp>

namespace stride {
namespace {

using codegen::Function;

Function small_function(double constant) {
  codegen::Tracer t;
  const auto x = t.input("x", 2);
  return t.function("f", {{"y", {sin(x[0]) * x[1] + constant, x[0] / x[1]}}});
}


std::filesystem::path fresh_cache(const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("stride-jit-test-" + tag + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(Jit, CompilesOnceThenLoadsFromTheCache) {
  codegen::JitOptions options;
  options.cache_dir = fresh_cache("cache");
  const Function f = small_function(0.25);
  const auto first = codegen::jit_compile({f}, options);
  EXPECT_FALSE(first.from_cache);
  const auto second = codegen::jit_compile({f}, options);
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(first.library, second.library);
  const std::vector<std::vector<double>> args = {{0.4, 1.5}};
  EXPECT_EQ(second.functions[0](args), f(args));
  // A different graph is a different library.
  const auto other = codegen::jit_compile({small_function(0.5)}, options);
  EXPECT_FALSE(other.from_cache);
  EXPECT_NE(other.library, first.library);
  std::filesystem::remove_all(options.cache_dir);
}

// Sends the JIT's messages to `lines` for its lifetime, then silences them.
struct CapturedJitMessages {
  std::vector<std::string> lines;
  CapturedJitMessages() {
    codegen::set_jit_messages([this](std::string_view line) { lines.emplace_back(line); });
  }
  ~CapturedJitMessages() { codegen::set_jit_messages({}); }
};

// Sets an environment variable for its lifetime.
struct ScopedEnvironment {
  std::string name;
  std::optional<std::string> old;
  ScopedEnvironment(std::string n, const std::string& value) : name(std::move(n)) {
    if (const char* v = std::getenv(name.c_str())) old = v;
    ::setenv(name.c_str(), value.c_str(), 1);
  }
  ~ScopedEnvironment() { old ? (void)::setenv(name.c_str(), old->c_str(), 1) : (void)::unsetenv(name.c_str()); }
};

// A compile says what it does, where, and how long it took; it runs in a CompileScope, which
// stopwatches leave out. A cache hit says nothing.
TEST(Jit, SaysWhatItCompilesAndCountsItsTime) {
  CapturedJitMessages messages;
  std::vector<std::string>& lines = messages.lines;
  codegen::JitOptions options;
  options.cache_dir = fresh_cache("messages");
  const double before = platform::compile_ms();
  const platform::Stopwatch stopwatch;
  const auto compiled = codegen::jit_compile({small_function(0.75)}, options);
  EXPECT_GT(compiled.compile_ms, 0.0);
  EXPECT_GE(platform::compile_ms() - before, compiled.compile_ms);  // the compiler, and emitting, loading
  EXPECT_EQ(stopwatch.compile_ms(), platform::compile_ms() - before);
  EXPECT_GE(stopwatch.elapsed_us(), 0.0);  // the wall time less the compile
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("stride: JIT: compiling 1 function (f; ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(" into " + options.cache_dir.string() + " (cached for later runs)"), std::string::npos)
      << lines[0];
  EXPECT_EQ(lines[1].rfind("stride: JIT: compiled " + compiled.library.string() + " in ", 0), 0u) << lines[1];

  const auto cached = codegen::jit_compile({small_function(0.75)}, options);
  EXPECT_TRUE(cached.from_cache);
  EXPECT_EQ(cached.compile_ms, 0.0);
  EXPECT_EQ(lines.size(), 2u);  // nothing said
  std::filesystem::remove_all(options.cache_dir);
}

// Native code (the default) and portable code of the same function are two libraries, and
// both compute the same values.
TEST(Jit, NativeAndPortableCodeAreCachedApart) {
  const CapturedJitMessages quiet;
  codegen::JitOptions options;
  options.cache_dir = fresh_cache("native");
  ASSERT_TRUE(options.native);
  const auto native = codegen::jit_compile({small_function(0.75)}, options);
  options.native = false;
  const auto portable = codegen::jit_compile({small_function(0.75)}, options);
  EXPECT_FALSE(portable.from_cache);
  EXPECT_NE(native.library, portable.library);
  const std::vector<std::vector<double>> x{{0.3, 1.7}};
  EXPECT_EQ(native.functions[0](x), portable.functions[0](x));
  std::filesystem::remove_all(options.cache_dir);
}

// A body of many parts is compiled as several translation units (one compiler or three at a
// time: the same library), linked, and computes what the interpreter computes, bit for bit; only
// the library stays in the cache folder.
TEST(Jit, UnitsCompiledInParallelComputeWhatTheInterpreterComputes) {
  CapturedJitMessages messages;
  codegen::Tracer t;
  const auto x = t.input("x", 2);
  auto y = x[0];
  for (int i = 0; i < 5000; ++i) y = sin(y) * x[1] + 0.001 * i;  // 10000 statements: 3 parts
  const Function long_body = t.function("long_body", {{"y", {y}}});
  codegen::JitOptions options;
  options.parallel = 1;
  options.cache_dir = fresh_cache("units-1");
  const auto one = codegen::jit_compile({long_body}, options);
  options.parallel = 3;
  options.cache_dir = fresh_cache("units-3");
  const auto three = codegen::jit_compile({long_body}, options);
  EXPECT_FALSE(three.from_cache);
  EXPECT_EQ(one.library.filename(), three.library.filename());
  ASSERT_EQ(messages.lines.size(), 4u);
  EXPECT_NE(messages.lines[0].find("in 4 units, 1 at once"), std::string::npos) << messages.lines[0];
  EXPECT_NE(messages.lines[2].find("in 4 units, 3 at once"), std::string::npos) << messages.lines[2];
  const codegen::Evaluator interpreted{codegen::Tape(long_body)};
  for (const std::vector<double>& point : {std::vector<double>{0.3, 0.9}, std::vector<double>{-1.2, 0.5}}) {
    const std::vector<std::vector<double>> value = one.functions[0]({point});
    EXPECT_EQ(three.functions[0]({point}), value);
    double out = 0.0;
    std::vector<double> work(static_cast<std::size_t>(interpreted.work_size()));
    const double* args[] = {point.data()};
    double* results[] = {&out};
    interpreted.eval(args, results, work.data());
    EXPECT_EQ(value[0][0], out);
  }
  for (const auto& dir : {one.library.parent_path(), three.library.parent_path()}) {
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1) << dir;
    std::filesystem::remove_all(dir);
  }
}

// The emitter keeps temporaries in C locals, passes between parts only what crosses them, and
// stores each output after the last write of its register: outputs from every part, an input
// and a constant as outputs, one value in two places, a skipped output — all bit for bit the
// interpreter's.
TEST(Jit, OutputsStoredWhereComputedAcrossPartsEqualTheInterpreter) {
  codegen::Tracer t;
  const auto x = t.input("x", 3);
  std::vector<codegen::Sym> values;
  auto a = x[0], b = x[2];
  for (int i = 0; i < 4500; ++i) {  // 9000 statements: 3 parts
    a = sin(a) * x[1] + b;
    b = b * 0.999 - 0.001 * i;
    values.push_back(a);
  }
  const Function f = t.function(
      "spread", {{"y", {values[10], values[2500], values[4499], x[1], codegen::Sym(2.5), values[10], b}},
                 {"z", {values[0] * x[2], values[3000] + values[4000]}}});
  codegen::JitOptions options;
  options.cache_dir = fresh_cache("spread");
  const auto compiled = codegen::jit_compile({f}, options);
  const codegen::Evaluator interpreted{codegen::Tape(f)};
  const std::vector<double> point{0.4, 0.7, -0.2};
  std::vector<double> work(static_cast<std::size_t>(std::max(interpreted.work_size(), compiled.functions[0].work_size())));
  for (const bool with_z : {true, false}) {
    std::vector<double> y_jit(7, -1.0), z_jit(2, -1.0), y(7), z(2);
    const double* args[] = {point.data()};
    double* jit_results[] = {y_jit.data(), with_z ? z_jit.data() : nullptr};
    compiled.functions[0].eval(args, jit_results, work.data());
    double* results[] = {y.data(), z.data()};
    interpreted.eval(args, results, work.data());
    EXPECT_EQ(y_jit, y);
    if (with_z)
      EXPECT_EQ(z_jit, z);
    else
      EXPECT_EQ(z_jit, std::vector<double>(2, -1.0));  // skipped: not written
  }
  std::filesystem::remove_all(compiled.library.parent_path());
}

TEST(Jit, AnOutputOverlappingAnInputIsRefusedInDebugBuilds) {
#ifdef NDEBUG
  GTEST_SKIP() << "checked in builds without NDEBUG (the sanitizer suite)";
#else
  codegen::JitOptions options;
  options.cache_dir = fresh_cache("overlap");
  const auto compiled = codegen::jit_compile({small_function(0.5)}, options);
  std::vector<double> buffer{0.3, 0.9, 0.0};
  std::vector<double> work(static_cast<std::size_t>(compiled.functions[0].work_size()) + 1);
  const double* args[] = {buffer.data()};
  double* in_place[] = {buffer.data() + 1};  // y[0..1] over x[1] and one past
  try {
    compiled.functions[0].eval(args, in_place, work.data());
    ADD_FAILURE() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_EQ(std::string(e.what()), "f: res[0] overlaps arg[0]; generated code needs outputs apart from inputs");
  }
  std::vector<double> apart(2);
  double* separate[] = {apart.data()};
  EXPECT_NO_THROW(compiled.functions[0].eval(args, separate, work.data()));
  std::filesystem::remove_all(compiled.library.parent_path());
#endif
}

// The compiler runs without a shell: a cache folder a shell would misread is just a folder.
TEST(Jit, CacheFolderNamesReachNoShell) {
  const CapturedJitMessages quiet;
  codegen::JitOptions options;
  options.cache_dir = fresh_cache("it's $(touch INJECTED) here");
  const auto compiled = codegen::jit_compile({small_function(1.25)}, options);
  EXPECT_EQ(compiled.library.parent_path(), options.cache_dir);
  EXPECT_TRUE(std::filesystem::exists(compiled.library));
  EXPECT_FALSE(std::filesystem::exists("INJECTED"));
  const std::vector<std::vector<double>> args = {{0.4, 1.5}};
  EXPECT_EQ(compiled.functions[0](args), small_function(1.25)(args));
  std::filesystem::remove_all(options.cache_dir);
}

// A function compiled on first use inside a solve (the ERK's exact Hessian, in Ipopt's first
// iteration) is reported as compile_ms, not counted in time_ms; the next solve compiles nothing.
TEST(Jit, CompileTimeInsideASolveIsReportedApart) {
  const CapturedJitMessages messages;
  const std::filesystem::path cache = fresh_cache("solve");
  const ScopedEnvironment jit_cache("STRIDE_JIT_CACHE", cache.string());
  catalogue::StandardProblem p = catalogue::make_standard_problem("cart_pole", {});
  solvers::IpoptSolver ipopt;
  const std::size_t setup_messages = messages.lines.size();  // the problem's first-order functions
  const solvers::NlpResult first = ipopt.solve(*p.nlp);
  EXPECT_EQ(first.status, solvers::SolveStatus::Solved) << first.message;
  EXPECT_EQ(messages.lines.size(), setup_messages + 2);  // the Hessian: compiling, compiled
  EXPECT_GT(first.compile_ms, 0.0);
  EXPECT_GE(first.time_ms, 0.0);
  const solvers::NlpResult second = ipopt.solve(*p.nlp);
  EXPECT_EQ(second.status, solvers::SolveStatus::Solved) << second.message;
  EXPECT_EQ(second.compile_ms, 0.0);
  std::filesystem::remove_all(cache);
}

TEST(Jit, CompilerFailureIsReported) {
  codegen::JitOptions options;
  options.cache_dir = fresh_cache("badcc");
  options.compiler = "/nonexistent/cc";
  const std::string m = testing::message_of([&] { (void)codegen::jit_compile({small_function(1.0)}, options); });
  EXPECT_NE(m.find("compilation failed"), std::string::npos) << m;
  EXPECT_NE(m.find("/nonexistent/cc"), std::string::npos) << m;
  std::filesystem::remove_all(options.cache_dir);
}

TEST(Jit, UnwritableCacheFolderIsNamed) {
  codegen::JitOptions options;
  options.cache_dir = "/proc/stride-jit";
  const std::string m = testing::message_of([&] { (void)codegen::jit_compile({small_function(2.0)}, options); });
  EXPECT_NE(m.find("cache folder /proc/stride-jit"), std::string::npos) << m;
}

TEST(Jit, DuplicateNamesAreRejected) {
  const std::string m = testing::message_of([&] { (void)codegen::jit_compile({small_function(1.0), small_function(2.0)}); });
  EXPECT_NE(m.find("two functions are named f"), std::string::npos) << m;
}

// A model whose dynamics writes one entry past xdot.
struct WritesPastOutputs : models::CartPole {
  template <class T>
  void dynamics(const T* x, const T* u, const T* p, T* xdot) const {
    CartPole::dynamics(x, u, p, xdot);
    xdot[nx] = x[0];
  }
};

// A model whose stage residual forgets r[2].
struct LeavesOutputUnassigned : models::CartPole {
  template <class T>
  void stage_residual(const T* x, const T* u, const T*, T* r) const {
    r[0] = x[0];
    r[1] = x[1];
    r[3] = x[3];
    r[4] = u[0];
  }
};

TEST(ModelTracing, WritingPastAnOutputIsCaught) {
  const std::string m = testing::message_of([] { (void)ocp::model_functions(WritesPastOutputs{}); });
  EXPECT_NE(m.find("model cart_pole: dynamics wrote xdot[4], past its 4 outputs"), std::string::npos) << m;
}

TEST(ModelTracing, AnUnassignedOutputIsCaught) {
  const std::string m = testing::message_of([] { (void)ocp::model_functions(LeavesOutputUnassigned{}); });
  EXPECT_NE(m.find("model cart_pole: stage_residual left r[2] unassigned"), std::string::npos) << m;
}

}  // namespace
}  // namespace stride
