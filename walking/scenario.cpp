#include "walking/scenario.hpp"

namespace stride::walking {

const ReferenceSegment& Scenario::reference_at(double t) const {
  std::size_t i = 0;
  while (i + 1 < references.size() && references[i + 1].start <= t) ++i;
  return references[i];
}

}  // namespace stride::walking
