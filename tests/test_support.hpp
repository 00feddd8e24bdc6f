#pragma once
// Small helpers shared by the test files.
#include <functional>
#include <stdexcept>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "models/registry.hpp"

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

template <class Tuple>
struct AsGtestTypes;
template <class... Ts>
struct AsGtestTypes<std::tuple<Ts...>> {
  using type = ::testing::Types<Ts...>;
};

/// Every shipped model, for TYPED_TEST_SUITE(Suite, ShippedModels, ModelName).
using ShippedModels = AsGtestTypes<models::ShippedModelTypes>::type;

/// Names typed tests after the model: Suite/cart_pole.Test.
struct ModelName {
  template <class M>
  static std::string GetName(int) {
    return std::string(M::name);
  }
};

}  // namespace stride::testing
