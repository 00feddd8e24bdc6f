// The expression graph: hash-consing (CSE), constant folding, algebraic simplification, and
// the interpreter on every operation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <stride/codegen/function.hpp>
#include <stride/codegen/graph.hpp>
#include <stride/codegen/sym.hpp>
#include <stride/codegen/tape.hpp>
#include <stride/ocp/scalar_math.hpp>

namespace stride {
namespace {
using namespace codegen;  // with stride's std math visible alongside, double stays double

TEST(Graph, CseMergesRepeatedSubexpressions) {
  Tracer t;
  const auto x = t.input("x", 3);
  // sin(x0 x1) is written three times, once with the factors swapped.
  const Sym y0 = sin(x[0] * x[1]) + x[2];
  const Sym y1 = sin(x[1] * x[0]) * x[2];
  const Sym y2 = sin(x[0] * x[1]) - exp(x[2]);
  const Function f = t.function("f", {{"y", {y0, y1, y2}}});
  // Without merging: 3 products, 3 sines, add, mul, exp, sub = 10 operations.
  EXPECT_EQ(f.operation_count(), 6u);  // mul, sin, add, mul, exp, sub
  EXPECT_EQ(y0.id() != y1.id(), true);
  EXPECT_GE(f.graph().merged_count(), 4u);
  const auto out = f({{0.3, -1.2, 0.7}});
  EXPECT_DOUBLE_EQ(out[0][0], std::sin(0.3 * -1.2) + 0.7);
  EXPECT_DOUBLE_EQ(out[0][1], std::sin(-1.2 * 0.3) * 0.7);
  EXPECT_DOUBLE_EQ(out[0][2], std::sin(0.3 * -1.2) - std::exp(0.7));
}

TEST(Graph, ConstantsFoldAndIdentitiesSimplify) {
  Graph g;
  TraceScope scope(g);
  const Sym x = Sym::node(g.input(0, 0));
  const std::size_t before = g.size();
  EXPECT_EQ((x + 0.0).id(), x.id());
  EXPECT_EQ((0.0 + x).id(), x.id());
  EXPECT_EQ((x * 1.0).id(), x.id());
  EXPECT_EQ((x - 0.0).id(), x.id());
  EXPECT_EQ((x / 1.0).id(), x.id());
  EXPECT_EQ((-(-x)).id(), x.id());
  EXPECT_TRUE(g.is_constant((x * 0.0).id(), 0.0));
  EXPECT_TRUE(g.is_constant((x - x).id(), 0.0));
  EXPECT_TRUE(g.is_constant((Sym(2.0) * 3.0 + 1.0).id(), 7.0));
  EXPECT_TRUE(g.is_constant(sqrt(Sym(16.0)).id(), 4.0));
  EXPECT_EQ(pow(x, 1.0).id(), x.id());
  EXPECT_EQ(pow(x, 2.0).id(), (x * x).id());
  EXPECT_EQ(if_else(Sym(1.0), x, Sym(5.0)).id(), x.id());
  EXPECT_TRUE(g.is_constant(if_else(Sym(0.0), x, Sym(5.0)).id(), 5.0));
  EXPECT_EQ(if_else(x < 1.0, x, x).id(), x.id());
  EXPECT_EQ((x + (-(x * 2.0))).id(), (x - x * 2.0).id());  // a + (-b) = a - b
  EXPECT_EQ((x - (-(x * 2.0))).id(), (x + x * 2.0).id());  // a - (-b) = a + b
  EXPECT_EQ((x * 3.0).id(), (3.0 * x).id());               // commutative operands ordered
  EXPECT_GT(g.size(), before);
}

TEST(Graph, ReadingAnUnassignedValueThrows) {
  Graph g;
  TraceScope scope(g);
  const Sym unset = Sym::unassigned();
  EXPECT_THROW((void)(unset + 1.0), std::logic_error);
  EXPECT_THROW((void)sin(Sym::guard()), std::logic_error);
}

TEST(Graph, SymOutsideATraceThrows) {
  EXPECT_THROW(Sym(1.0), std::logic_error);
}

// Every operation, interpreted, against the C library on doubles.
TEST(Tape, EveryOperationMatchesDoubleArithmetic) {
  Tracer t;
  const auto v = t.input("v", 3);
  const Sym a = v[0], b = v[1], c = v[2];
  std::vector<Sym> y = {-a, a + b, a - b, a * b, a / b, sin(a), cos(a), tan(a), exp(a),
                        log(c), sqrt(c), pow(c, b), tanh(a), atan2(a, b), fabs(a), fmin(a, b),
                        fmax(a, b), if_else(a < b, a, b), if_else(a <= b, c, b),
                        if_else(a == b, c, b), if_else(a != b, c, b), if_else(a > b, c, b),
                        if_else(a >= b, c, b), sign(a)};
  const Function f = t.function("all_ops", {{"y", y}});
  for (const auto& point : std::vector<std::array<double, 3>>{{0.3, -1.1, 2.5}, {-0.7, 0.4, 0.2}, {0.5, 0.5, 1.0}}) {
    const double A = point[0], B = point[1], C = point[2];
    const std::vector<double> expected = {
        -A, A + B, A - B, A * B, A / B, std::sin(A), std::cos(A), std::tan(A), std::exp(A),
        std::log(C), std::sqrt(C), std::pow(C, B), std::tanh(A), std::atan2(A, B), std::fabs(A),
        std::fmin(A, B), std::fmax(A, B), A < B ? A : B, A <= B ? C : B, A == B ? C : B,
        A != B ? C : B, A > B ? C : B, A >= B ? C : B, A > 0 ? 1.0 : (A < 0 ? -1.0 : 0.0)};
    const auto out = f({{A, B, C}});
    ASSERT_EQ(out[0].size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k)
      EXPECT_EQ(out[0][k], expected[k]) << "operation " << k << " at " << A << ", " << B << ", " << C;
  }
}

TEST(Tape, RegistersAreReused) {
  Tracer t;
  const auto x = t.input("x", 1);
  Sym s = x[0];
  for (int k = 0; k < 200; ++k) s = sin(s) + 0.5 * s;  // a long chain: few live values
  const Function f = t.function("chain", {{"y", {s}}});
  const Tape tape(f);
  // Per step: sin, and 0.5 * s fused into the sum (mul_add); then the final Return.
  EXPECT_EQ(tape.instructions().size(), 401u);
  EXPECT_LE(tape.work_size() - tape.temporary_offset(), 3);
  double y = 0.1;
  for (int k = 0; k < 200; ++k) y = std::sin(y) + 0.5 * y;
  EXPECT_DOUBLE_EQ(f({{0.1}})[0][0], y);
}

TEST(Function, WrongArgumentsAreClearErrors) {
  Tracer t;
  const auto x = t.input("x", 2);
  const Function f = t.function("f", {{"y", {x[0] * x[1]}}});
  try {
    (void)f({{1.0, 2.0, 3.0}});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("argument 0 has 3 entries, expects 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)f({}), std::invalid_argument);
}

TEST(Function, UnassignedOutputIsAnError) {
  Tracer t;
  const auto x = t.input("x", 1);
  EXPECT_THROW((void)t.function("f", {{"y", {x[0], Sym::unassigned()}}}), std::logic_error);
}

}  // namespace
}  // namespace stride
