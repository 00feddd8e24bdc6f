// ocp::check_traced_matches_double (ocp/model_check.hpp): a model outside namespace stride whose
// math resolves differently for double and traced values is caught; with `using namespace
// stride::math;` the same model agrees (issue 15: unqualified abs(x) of a double was C's
// int abs(int)). The user's models are in user_models.cpp, a file that, like a user's, includes
// only stride's headers: GoogleTest's bring a global abs(double) that would hide the mistake.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <string_view>

#include <stride/models/hanging_chain.hpp>
#include <stride/models/point_mass_3d.hpp>
#include <stride/ocp/model_check.hpp>

#include "user_models.hpp"

namespace stride::ocp {
namespace {

TEST(ModelCheck, AbsOfADoubleOutsideStrideIsCaught) {
  // Without stride::math, abs of a double is C's int abs(int): |−0.7| becomes 0.
  EXPECT_EQ(user_models::truncating_abs_of(-0.7), 0.0) << "the user's TU should see only int abs(int)";
  try {
    user_models::check_abs_model_without_math();
    FAIL() << "the truncating abs went unnoticed";
  } catch (const ModelError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("model user_abs: dynamics output 0 is"), std::string::npos) << m;
    EXPECT_NE(m.find("with doubles but"), std::string::npos) << m;
    EXPECT_NE(m.find("using namespace stride::math;"), std::string::npos) << m;
  }
}

TEST(ModelCheck, WithStrideMathTheSameModelAgrees) {
  EXPECT_NO_THROW(user_models::check_abs_model_with_math());
}

TEST(ModelCheck, ShippedModelsAgree) {
  ModelCheckOptions positive;  // lengths and heights stay away from zero
  positive.lower = 0.5;
  positive.upper = 1.5;
  EXPECT_NO_THROW(check_traced_matches_double(models::PointMass3d{}, positive));
  EXPECT_NO_THROW(check_traced_matches_double(models::HangingChain<2>{}, positive));
}

}  // namespace
}  // namespace stride::ocp
