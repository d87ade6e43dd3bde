#include "mav_mapper/hypothesis.hpp"

namespace mav::mapper {

const char* hypothesis_name(Hypothesis h) {
  switch (h) {
    case Hypothesis::kMean:
      return "mean";
    case Hypothesis::kNear:
      return "near";
    case Hypothesis::kFar:
      return "far";
  }
  return "unknown";
}

}  // namespace mav::mapper
