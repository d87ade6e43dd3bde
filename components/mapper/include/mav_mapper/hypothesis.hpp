#pragma once
// The three interpretations of one semi-dense depth map (seed Sec. IV-C "multiple predictions"):
// the inverse-depth mean mu and one standard deviation sigma to either side,
//     mean = 1 / mu,   near = 1 / (mu + sigma),   far = 1 / (mu - sigma)  (+inf if mu - sigma <= 0).
// The planner scores every trajectory in all three maps and keeps the one least likely to collide
// on average, hedging against a near obstacle mispredicted far away (the fatal case of Fig. 4).
// The numbering matches idl/mav_mapping.idl (DepthHypothesis) and
// components/semidense/include/mav_semidense/depth_hypotheses.hpp.
#include <array>

namespace mav::mapper {

enum class Hypothesis { kMean = 0, kNear = 1, kFar = 2 };
inline constexpr int kHypothesisCount = 3;
inline constexpr std::array<Hypothesis, kHypothesisCount> kAllHypotheses = {Hypothesis::kMean, Hypothesis::kNear,
                                                                            Hypothesis::kFar};

/// "mean", "near", "far" (also the .bt file stems of MultiHypothesisMap::save_bt).
const char* hypothesis_name(Hypothesis h);

inline constexpr int index_of(Hypothesis h) { return static_cast<int>(h); }

}  // namespace mav::mapper
