#pragma once
#include <stdexcept>

namespace stride::walking {

/// A scenario file is malformed, incomplete or inconsistent. The message starts with
/// "FILE:LINE:COLUMN: KEY: " (the key as a dotted path, e.g. "references[2].vx") where known.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace stride::walking
