#pragma once
// Models written the way a user writes them, in namespaces of their own (user_models.cpp,
// which includes nothing but stride's headers), for test_model_check.cpp.
namespace user_models {

/// Unqualified abs of a double where the user's models see it: C's int abs(int) truncates.
double truncating_abs_of(double x);
/// check_traced_matches_double on the model without `using namespace stride::math;` (throws).
void check_abs_model_without_math();
/// The same model with it (does not throw).
void check_abs_model_with_math();

}  // namespace user_models
