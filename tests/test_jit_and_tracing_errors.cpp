// The JIT's cache and failure paths, and the guards that catch a model function writing past
// its outputs or leaving one unassigned.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <filesystem>
#include <unistd.h>

#include "codegen/jit.hpp"
#include "models/cart_pole.hpp"
#include "ocp/model_functions.hpp"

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
