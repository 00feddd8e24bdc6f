#pragma once
// Small helpers shared by the test files.
#include <functional>
#include <stdexcept>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include <stride/catalogue/registry.hpp>

namespace stride::testing {

/// The message of the exception `f` throws, or "(no exception)".
inline std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

/// The message of the std::invalid_argument `f` throws; a test failure if it throws nothing.
inline std::string invalid_argument_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return {};
}

/// Whether `text` contains `part`, with both in the failure message.
inline ::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

template <class Tuple>
struct AsGtestTypes;
template <class... Ts>
struct AsGtestTypes<std::tuple<Ts...>> {
  using type = ::testing::Types<Ts...>;
};

/// Every shipped model, for TYPED_TEST_SUITE(Suite, ShippedModels, ModelName).
using ShippedModels = AsGtestTypes<catalogue::ShippedModelTypes>::type;

/// Names typed tests after the model: Suite/cart_pole.Test.
struct ModelName {
  template <class M>
  static std::string GetName(int) {
    return std::string(M::name);
  }
};

}  // namespace stride::testing
