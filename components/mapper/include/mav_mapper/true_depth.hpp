#pragma once
// The oracle baseline's input (Fig. 9): the simulator's true depth turned into the mapper's
// inverse depth + variance, with an uncertainty the caller chooses. With none the three
// hypotheses coincide (the single planner's margin); with the relative sigma the VO typically
// reports, the near and far maps are the same ghost obstacles the multi-hypothesis planner steers
// around, around a perfect mean — so the oracle differs from the flight system by its depth only.
#include <opencv2/core.hpp>

#include "mav_mapper/depth_frame.hpp"

namespace mav::mapper {

/// Fills frame.inv_depth_per_m / inv_depth_var (CV_32FC1, depth_m's size) from depth_m (CV_32FC1
/// metres; NaN, inf or <= 0 = no depth, left at 0). mu = 1/z; sigma_mu = relative_sigma * mu (to
/// first order the relative sigma of the depth itself), so the near map's surface is at
/// z / (1 + relative_sigma) and the far one's at z / (1 - relative_sigma). relative_sigma 0 gives
/// a negligible variance (1e-12: 0 would read as "no estimate"). Throws std::invalid_argument for
/// another image type or relative_sigma outside [0, 0.5].
void set_inverse_depth_from_truth(const cv::Mat& depth_m, double relative_sigma, DepthFrame& frame);

}  // namespace mav::mapper
