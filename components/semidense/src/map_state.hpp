#pragma once
// The state behind KeyframeDepthMap (pimpl): per-pixel planes of the keyframe and the buffer of
// reference frames. The stages (observe, regularize, propagate) are free functions on it, one
// file each.
#include <cstdint>
#include <deque>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "mav_semidense/depth_map_options.hpp"
#include "mav_semidense/intrinsics.hpp"
#include "image_ops.hpp"
#include "mav_semidense/observe_stats.hpp"

namespace mav::semidense::detail {

/// A buffered reference candidate: p_frame = T_frame_kf * p_kf, relative to the CURRENT keyframe.
struct ReferenceFrame {
  cv::Mat image;    ///< CV_8UC1, owned copy
  cv::Mat image_f;  ///< the same as CV_32FC1, for the sampling loops
  Eigen::Isometry3d T_frame_kf = Eigen::Isometry3d::Identity();
  std::int64_t t_ns = 0;
  std::uint32_t id = 0;  ///< strictly increasing over the map's life; 0 is never used
};

/// A keyframe estimate moved into the next keyframe (propagate.cpp), before the occlusion test.
struct PropagatedPoint {
  int idx;          ///< nearest pixel of the new keyframe
  float d, var;     ///< propagated inverse depth and variance
  std::int16_t validity;
};

/// What observe_frame() did over one range of candidates (ranges may run on several threads).
struct ObserveChunk {
  ObserveStats stats;
  double age_frames_sum = 0.0, age_s_sum = 0.0;
  std::size_t age_count = 0;
  std::int64_t valid_delta = 0;  ///< estimates created minus removed
  std::vector<float> fs, ssd;    ///< line samples and SSDs (scratch, kept between frames)
  void reset() {
    stats = {};
    age_frames_sum = age_s_sum = 0.0;
    age_count = 0;
    valid_delta = 0;
  }
};

struct MapState {
  Intrinsics cam;
  DepthMapOptions opt;

  bool has_keyframe = false;
  cv::Mat kf_image;              ///< CV_8UC1
  cv::Mat kf_image_f;            ///< the same as CV_32FC1
  std::int64_t kf_t_ns = 0;
  std::int64_t last_t_ns = 0;    ///< newest stamp seen (keyframe or observed frame)
  cv::Mat kf_gx, kf_gy;          ///< CV_32FC1 gradients of kf_image, levels / pixel
  std::vector<Candidate> candidates;  ///< pixels observe() may use (select_gradient_pixels)
  std::size_t creation_cursor = 0;    ///< candidate where observe() starts (creation budget)

  cv::Mat inv_depth;   ///< CV_32FC1, NaN = none
  cv::Mat inv_var;     ///< CV_32FC1, NaN = none
  cv::Mat validity;    ///< CV_16SC1, 0 = none
  cv::Mat last_ref;    ///< CV_32SC1 (stored as int32): id of the last frame fused into the pixel
  std::size_t valid = 0;

  std::deque<ReferenceFrame> frames;  ///< oldest first
  std::uint32_t next_frame_id = 1;
  std::uint32_t anchor_id = 0;  ///< first frame observed against the current keyframe, 0 = none yet

  // Scratch reused by every call (no per-pixel allocation).
  std::vector<ObserveChunk> observe_chunks;  ///< observe(): per candidate range
  std::vector<int> candidates_scratch, far_edge_scratch;
  std::vector<std::vector<int>> band_remove, band_far_edge;  ///< regularize(): per row band
  std::vector<float> pad_d, pad_v, pad_iv;
  std::vector<PropagatedPoint> propagated_scratch;  ///< propagate(): pass 1 output
  cv::Mat propagation_zbuf;  ///< propagate(): nearest inverse depth over the footprints  ///< regularize(): NaN-padded copies of the planes

  /// Sets up keyframe planes for `image_u8` (copied): no depth, gradients and candidates.
  void reset_keyframe(const cv::Mat& image_u8, std::int64_t t_ns);
  /// Removes the estimate of pixel index i.
  void invalidate(int i) {
    inv_depth.ptr<float>()[i] = kNaN;
    inv_var.ptr<float>()[i] = kNaN;
    validity.ptr<std::int16_t>()[i] = 0;
    --valid;
  }
  std::size_t count_valid() const;

  static constexpr float kNaN = __builtin_nanf("");
};

ObserveStats observe_frame(MapState& s, const cv::Mat& image_u8, std::int64_t t_ns, const Eigen::Isometry3d& T_frame_kf);
std::size_t regularize_map(MapState& s);
void propagate_map(MapState& s, const cv::Mat& image_u8, std::int64_t t_ns, const Eigen::Isometry3d& T_newkf_oldkf);

}  // namespace mav::semidense::detail
