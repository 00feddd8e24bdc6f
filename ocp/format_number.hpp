#pragma once
// Numbers in error messages: the shortest form that reads back to the same double, and NaN,
// inf, -inf spelled out.
#include <charconv>
#include <cmath>
#include <string>

namespace stride::ocp {

inline std::string format_number(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);  // shortest form
  return std::string(buffer, result.ptr);
}

}  // namespace stride::ocp
