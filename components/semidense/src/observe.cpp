// observe(): epipolar stereo of keyframe pixels against an adaptively chosen reference frame and
// fusion with the prior (seed Sec. IV-A "Mapping"; Engel, Sturm, Cremers ICCV 2013).
//
// Geometry. For keyframe pixel x = (u, v) with ray x~ = K^-1 (u, v, 1) and a reference frame with
// p_ref = R p_kf + t, the point at inverse depth d projects to
//     p(d) = (A + B d)_xy / (A + B d)_z,   A = K R K^-1 (u, v, 1),  B = K t,
// a straight epipolar segment as d runs over [d_lo, d_hi]. The depth in the reference frame is
// z_ref = (A_z + B_z d) / d, so the scale change is z_kf / z_ref = 1 / (A_z + B_z d), and
//     dp/dd = (B_xy - p B_z) / (A_z + B_z d)      (reference pixels per unit inverse depth).
#include <algorithm>
#include <cmath>
#include <limits>

#include "image_ops.hpp"
#include "mav_semidense/inverse_depth_math.hpp"
#include "map_state.hpp"

namespace mav::semidense::detail {

namespace {

struct FrameGeom {
  const ReferenceFrame* frame = nullptr;
  Eigen::Matrix3d H;  ///< K R K^-1: the homography of points at infinity
  Eigen::Vector3d B;  ///< K t
  Eigen::Vector3d c;  ///< reference camera centre in keyframe coordinates, -R^T t
  int age = 0;        ///< 0 = the frame being observed
};

inline Eigen::Vector2d dehomog(const Eigen::Vector3d& h) { return {h.x() / h.z(), h.y() / h.z()}; }

/// t-interval of the line P0 + t dir inside [lo, hi_x) x [lo, hi_y); empty when t_in > t_out.
void clip_line(const Eigen::Vector2d& P0, const Eigen::Vector2d& dir, double lo, double hi_x, double hi_y,
               double& t_in, double& t_out) {
  t_in = -std::numeric_limits<double>::infinity();
  t_out = std::numeric_limits<double>::infinity();
  const double his[2] = {hi_x, hi_y};
  for (int a = 0; a < 2; ++a) {
    if (std::abs(dir[a]) < 1e-12) {
      if (P0[a] < lo || P0[a] >= his[a]) t_in = 1.0, t_out = 0.0;
      continue;
    }
    double t0 = (lo - P0[a]) / dir[a], t1 = (his[a] - P0[a]) / dir[a];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
}

/// Keyframe intensities at (u, v) + k (dx, dy), k = -2..2.
inline void sample_keyframe(const cv::Mat& img_f, int u, int v, double dx, double dy, float out[5]) {
  const float* data = img_f.ptr<float>();
  const std::size_t stride = img_f.step1();
  for (int m = 0; m < 5; ++m) {
    out[m] = bilinear_f(data, stride, static_cast<float>(u + (m - 2) * dx), static_cast<float>(v + (m - 2) * dy));
  }
}
/// The centre sample's own gradient along the line, |I(+1) - I(-1)| / 2.
inline float own_gradient(const float kv[5]) { return std::abs(kv[3] - kv[1]) * 0.5f; }
/// The largest step between consecutive samples.
inline float max_step(const float kv[5]) {
  return std::max(std::max(std::abs(kv[1] - kv[0]), std::abs(kv[2] - kv[1])),
                  std::max(std::abs(kv[3] - kv[2]), std::abs(kv[4] - kv[3])));
}

/// Candidate ranges of a frame without a creation budget, and the fewest candidates worth a
/// range of their own (below that the pool's hand-off costs more than it saves).
constexpr std::size_t kObserveChunks = 8;
constexpr std::size_t kMinCandidatesPerChunk = 512;

/// Adds the per-pixel counts of a range's stats (the ages are averaged separately).
void add_counts(ObserveStats& into, const ObserveStats& from) {
  into.tried += from.tried;
  into.new_hypotheses += from.new_hypotheses;
  into.fused += from.fused;
  into.dropped += from.dropped;
  into.skipped_waiting += from.skipped_waiting;
  into.skipped_no_baseline += from.skipped_no_baseline;
  into.skipped_gradient += from.skipped_gradient;
  into.skipped_contour += from.skipped_contour;
  into.skipped_no_reference += from.skipped_no_reference;
  into.skipped_budget += from.skipped_budget;
  into.failed_out_of_image += from.failed_out_of_image;
  into.failed_match_error += from.failed_match_error;
  into.failed_at_search_end += from.failed_at_search_end;
  into.failed_ambiguous += from.failed_ambiguous;
  into.failed_out_of_range += from.failed_out_of_range;
  into.failed_incompatible += from.failed_incompatible;
  into.failed_uncertain += from.failed_uncertain;
  into.max_reference_age_frames = std::max(into.max_reference_age_frames, from.max_reference_age_frames);
}

}  // namespace

ObserveStats observe_frame(MapState& s, const cv::Mat& image_u8, std::int64_t t_ns, const Eigen::Isometry3d& T_frame_kf) {
  const DepthMapOptions& o = s.opt;
  const Intrinsics& cam = s.cam;
  ObserveStats st;

  // The new frame joins the buffer first: it is itself a reference candidate (the newest).
  // When full, the oldest frame goes, except the anchor (the first frame observed against this
  // keyframe: the smallest baseline, which pixels without prior need once the newer frames'
  // whole epipolar lines have grown too long to search).
  ReferenceFrame recycled;  // the evicted frame's pixel buffers are reused (no page faults)
  if (static_cast<int>(s.frames.size()) >= o.reference_buffer_frames) {
    const bool keep_front = s.frames.front().id == s.anchor_id && s.frames.size() >= 2;
    const auto victim = s.frames.begin() + (keep_front ? 1 : 0);
    recycled = std::move(*victim);
    s.frames.erase(victim);
  }
  s.frames.push_back(std::move(recycled));
  ReferenceFrame& newest = s.frames.back();
  image_u8.copyTo(newest.image);
  newest.image.convertTo(newest.image_f, CV_32FC1);
  newest.T_frame_kf = T_frame_kf;
  newest.t_ns = t_ns;
  newest.id = s.next_frame_id++;
  // A pixel without prior whose first match failed is not tried again before this frame id
  // (LSD blacklists such pixels): most of them fail again, and each try searches a whole line.
  const auto retry_until = static_cast<std::int32_t>(newest.id + static_cast<std::uint32_t>(o.creation_retry_frames) - 1);
  if (s.anchor_id == 0) s.anchor_id = newest.id;
  s.last_t_ns = t_ns;

  Eigen::Matrix3d K;
  K << cam.fx, 0.0, cam.cx, 0.0, cam.fy, cam.cy, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d K_inv = K.inverse();
  const int n_frames = static_cast<int>(s.frames.size());
  FrameGeom geoms[64];
  for (int j = 0; j < n_frames; ++j) {
    const ReferenceFrame& f = s.frames[n_frames - 1 - j];  // newest first
    const Eigen::Matrix3d R = f.T_frame_kf.linear();
    const Eigen::Vector3d t = f.T_frame_kf.translation();
    geoms[j].frame = &f;
    geoms[j].H = K * R * K_inv;
    geoms[j].B = K * t;
    geoms[j].c = -R.transpose() * t;
    geoms[j].age = j;
  }

  // Candidate order: largest baseline (reference camera centre farthest from the keyframe's) first.
  int order[64];
  for (int j = 0; j < n_frames; ++j) order[j] = j;
  std::sort(order, order + n_frames, [&](int a, int b) { return geoms[a].c.squaredNorm() > geoms[b].c.squaredNorm(); });
  const Eigen::Vector3d c_new = geoms[0].c;
  const bool newest_has_baseline = c_new.norm() > 1e-9;
  // The pre-check uses the newest frame's line and demands only this fraction of the limit.
  constexpr double kPrecheck = 0.9;

  // Variance inflation of every estimate (LSD x1.01 per frame), and the variance limit.
  const float inflate = static_cast<float>(o.variance_inflation_per_frame);
  const float max_var = static_cast<float>(o.max_inv_depth_sigma * o.max_inv_depth_sigma);
  {
    float* var = s.inv_var.ptr<float>();
    const std::size_t n = s.inv_var.total();
    for (std::size_t i = 0; i < n; ++i) var[i] *= inflate;  // NaN stays NaN; vectorised
    for (std::size_t i = 0; i < n; ++i) {
      if (var[i] > max_var) {  // false for NaN
        s.invalidate(static_cast<int>(i));
        ++st.dropped;
      }
    }
  }

  float* inv = s.inv_depth.ptr<float>();
  float* var = s.inv_var.ptr<float>();
  std::int16_t* validity = s.validity.ptr<std::int16_t>();
  std::int32_t* last_ref = s.last_ref.ptr<std::int32_t>();
  const int w = cam.width;
  const double d_min_global = 1.0 / o.max_depth_m, d_max_global = 1.0 / o.min_depth_m;
  const double margin = 2.0;  // reference projections checked this far inside the image
  const double cos_view = std::cos(o.max_view_angle_deg * M_PI / 180.0);
  const double sp = o.sample_spacing_px;
  const double max_len = o.max_search_length_px;
  const double bil_hi_x = w - 1.0 - 1e-3, bil_hi_y = cam.height - 1.0 - 1e-3;
  const float ssd_max = static_cast<float>(5.0 * o.max_match_rms * o.max_match_rms);
  const double min_grad = o.min_epipolar_gradient;
  const float min_own_fraction = static_cast<float>(o.min_own_gradient_fraction);
  const double cos_grad2 = o.min_gradient_epipolar_cos * o.min_gradient_epipolar_cos;
  const int max_positions = static_cast<int>(std::ceil(max_len / (sp / o.max_scale_change))) + 16;
  std::int32_t max_id = 0;
  for (int j = 0; j < n_frames; ++j) max_id = std::max(max_id, static_cast<std::int32_t>(geoms[j].frame->id));
  st.candidates = s.candidates.size();
  const std::size_t n_cand = s.candidates.size();
  const std::size_t start = n_cand > 0 ? s.creation_cursor % n_cand : 0;
  const int budget = o.max_creation_searches_per_frame;
  int creations = 0;
  bool budget_out = false;

  // Candidates [ci_begin, ci_end) of this frame's order. Each touches its own pixel's planes
  // only, so ranges can run on several threads; what they count is summed in range order.
  const auto observe_range = [&](std::size_t ci_begin, std::size_t ci_end, ObserveChunk& out) {
    out.fs.resize(static_cast<std::size_t>(max_positions) + 8);
    out.ssd.resize(static_cast<std::size_t>(max_positions) + 8);
    float* fs = out.fs.data();
    float* ssd = out.ssd.data();
    ObserveStats& st = out.stats;
    // Removes pixel idx's estimate; the map's valid count is settled after the ranges.
    const auto drop = [&](int idx) {
      inv[idx] = MapState::kNaN;
      var[idx] = MapState::kNaN;
      validity[idx] = 0;
      --out.valid_delta;
    };
    // Validity decrement of a contradicted hypothesis; true when it was dropped.
    const auto penalise = [&](int idx) {
      if (o.validity_decrement_contradicted == 0) return false;
      validity[idx] = static_cast<std::int16_t>(validity[idx] - o.validity_decrement_contradicted);
      if (validity[idx] > 0) return false;
      drop(idx);
      return true;
    };
    for (std::size_t ci = ci_begin; ci < ci_end; ++ci) {
      const std::size_t cidx = start + ci < n_cand ? start + ci : start + ci - n_cand;
      const Candidate& cand = s.candidates[cidx];
      const int idx = cand.idx, u = cand.u, v = cand.v;
      if (last_ref[idx] >= max_id) {  // every buffered frame used or backed off
        ++st.skipped_waiting;
        continue;
      }
      const bool prior = inv[idx] == inv[idx];
      if (!prior && budget > 0 && creations >= budget) {
        if (!budget_out) s.creation_cursor = cidx, budget_out = true;  // the next frame starts here
        ++st.skipped_budget;
        continue;
      }
      const double d_p = prior ? inv[idx] : 0.0;
      const double var_p = prior ? var[idx] : 0.0;
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);

      // ---- Cheap pre-check: gradient along the newest frame's epipolar line (the lines of all
      // buffered frames are close to it on a smooth path; the exact test follows the choice). ----
      const double gx = cand.gx, gy = cand.gy;
      const double g2 = gx * gx + gy * gy;
      if (newest_has_baseline) {
        const double px = cam.fx * (c_new.z() * ray.x() - c_new.x()), py = cam.fy * (c_new.z() * ray.y() - c_new.y());
        const double pn2 = px * px + py * py;
        const double gl_pre = gx * px + gy * py;
        // |<g, l>| >= min_grad and <g, l>^2 >= cos^2 |g|^2, with l = (px, py) / |p|, both relaxed.
        if (gl_pre * gl_pre < kPrecheck * kPrecheck * std::max(min_grad * min_grad, cos_grad2 * g2) * pn2) {
          ++st.skipped_gradient;
          last_ref[idx] = retry_until;  // the line direction changes slowly: back off
          continue;
        }
      }

      // ---- Adaptive baseline (rule in keyframe_depth_map.hpp): the unused frame with the
      // largest baseline that passes the overlap, view-angle, scale and search-length limits. ----
      int best_j = -1;
      double best_d_hi = 0.0;
      bool any_baseline = false;
      Eigen::Vector3d best_A = Eigen::Vector3d::Zero();
      Eigen::Vector2d best_far = Eigen::Vector2d::Zero(), best_near = Eigen::Vector2d::Zero();
      for (int oi = 0; oi < n_frames; ++oi) {
        const int j = order[oi];
        const FrameGeom& g = geoms[j];
        if (static_cast<std::int32_t>(g.frame->id) <= last_ref[idx]) continue;
        const Eigen::Vector3d A = g.H * Eigen::Vector3d(u, v, 1.0);
        if (A.z() <= 1e-6) continue;  // the ray's point at infinity is behind the reference camera
        // Point at least min_depth in front of the reference camera too: A_z + B_z d >= min_depth d.
        double d_hi = d_max_global;
        const double den = o.min_depth_m - g.B.z();
        if (den > 0.0) d_hi = std::min(d_hi, A.z() / den);
        if (d_hi <= d_min_global) continue;
        const Eigen::Vector2d p_far = dehomog(A + g.B * d_min_global);
        const Eigen::Vector2d p_near = dehomog(A + g.B * d_hi);
        const double full_len = (p_near - p_far).norm();
        if (!(full_len >= o.min_epipolar_length_px)) break;  // smaller baselines give shorter lines
        any_baseline = true;
        if (prior) {
          const double d_c = std::clamp(d_p, d_min_global, d_hi);
          const double z = A.z() + g.B.z() * d_c;  // = 1 / scale change
          if (z * o.max_scale_change < 1.0 || z > o.max_scale_change) continue;
          const Eigen::Vector2d p = dehomog(A + g.B * d_c);
          if (p.x() < margin || p.y() < margin || p.x() > w - 1 - margin || p.y() > cam.height - 1 - margin) continue;
          const Eigen::Vector3d b = ray / d_c - g.c;  // reference ray to the point, keyframe frame
          if (ray.dot(b) < cos_view * ray.norm() * b.norm()) continue;
        } else {
          // No prior: the whole line is searched, so it must fit (no LSD-style cropping, which
          // invents far depths for near points), and its far end must be in view.
          if (full_len > max_len) continue;
          if (p_far.x() < margin || p_far.y() < margin || p_far.x() > w - 1 - margin || p_far.y() > cam.height - 1 - margin) {
            continue;
          }
        }
        best_j = j, best_d_hi = d_hi, best_A = A, best_far = p_far, best_near = p_near;
        break;
      }
      if (best_j < 0) {
        if (any_baseline) {
          ++st.skipped_no_reference;
          last_ref[idx] = retry_until;  // back off: no frame of the buffer will change that soon
        } else {
          ++st.skipped_no_baseline;
        }
        continue;
      }
      const FrameGeom& g = geoms[best_j];
      const Eigen::Vector3d& A = best_A;

      // ---- Gradient along the keyframe epipolar line (through x and the epipole of g.c). ----
      double lx = cam.fx * (g.c.z() * ray.x() - g.c.x());
      double ly = cam.fy * (g.c.z() * ray.y() - g.c.y());
      const double ln = std::sqrt(lx * lx + ly * ly);
      if (ln < 1e-12) {
        ++st.skipped_no_baseline;
        continue;
      }
      lx /= ln, ly /= ln;
      const double gl = gx * lx + gy * ly;
      if (std::abs(gl) < min_grad || gl * gl < cos_grad2 * g2) {
        ++st.skipped_gradient;
        last_ref[idx] = retry_until;
        continue;
      }

      // ---- Search interval on the reference epipolar line, parameterised by t (pixels). ----
      const Eigen::Vector2d P0 = best_far;
      const Eigen::Vector2d lF = (best_near - best_far).normalized();
      const auto t_of = [&](double d) { return (dehomog(A + g.B * d) - P0).dot(lF); };
      double d_a = d_min_global, d_b = best_d_hi;
      if (prior) {
        const double sd = std::sqrt(var_p);
        d_a = std::max(d_p - 2.0 * sd, d_min_global);
        d_b = std::min(d_p + 2.0 * sd, best_d_hi);
        if (d_a >= d_b) {
          ++st.failed_out_of_range;
        if (!prior) last_ref[idx] = retry_until;  // back off: no new try for a few frames
          continue;
        }
      }
      double t_a = t_of(d_a), t_b = t_of(d_b);
      if (t_b - t_a > max_len) {  // only with a prior: crop around it
        const double tc = t_of(std::clamp(d_p, d_a, d_b));
        t_a = tc - 0.5 * max_len, t_b = tc + 0.5 * max_len;
      }
      if (t_b - t_a < 2.0) {  // at least +-1 px so the parabola has neighbours
        const double tm = 0.5 * (t_a + t_b);
        t_a = tm - 1.0, t_b = tm + 1.0;
      }

      // ---- Orientation and local scale of the keyframe line in the reference image. ----
      // One keyframe pixel along (lx, ly) at the middle depth of the segment maps to q in the
      // reference: its component along lF orients the keyframe samples and sets the step.
      const double t_mid = 0.5 * (t_a + t_b);
      const Eigen::Vector2d p_mid = P0 + t_mid * lF;
      const int ax = std::abs(lF.x()) >= std::abs(lF.y()) ? 0 : 1;  // dominant axis for p -> d
      const auto d_of = [&](const Eigen::Vector2d& q) {
        return (A[ax] - q[ax] * A.z()) / (q[ax] * g.B.z() - g.B[ax]);
      };
      double d_mid = prior ? std::clamp(d_p, d_a, d_b) : std::clamp(d_of(p_mid), d_min_global, best_d_hi);
      const Eigen::Vector3d A2 = A + g.H.col(0) * lx + g.H.col(1) * ly;
      const Eigen::Vector2d q = dehomog(A2 + g.B * d_mid) - dehomog(A + g.B * d_mid);
      double along = q.dot(lF);
      if (along < 0.0) lx = -lx, ly = -ly, along = -along;
      const double scale = std::clamp(along, 1.0 / o.max_scale_change, o.max_scale_change);
      const double step = sp * scale;  // reference pixels between samples and between positions

      // ---- Keyframe samples (5, spacing sp, oriented with lF) and the contour test. ----
      float kv[5];
      sample_keyframe(s.kf_image_f, u, v, sp * lx, sp * ly, kv);
      // Occluding contours: a pixel whose own gradient along the line is small next to the
      // strongest step in its window sits beside an edge, not on it; matching it would give it
      // the depth of the edge (foreground fattening onto the textureless sky/fog behind trees).
      if (own_gradient(kv) < min_own_fraction * max_step(kv)) {
        ++st.skipped_contour;
        last_ref[idx] = retry_until;
        continue;
      }
      ++st.tried;
      if (budget > 0) creations += !prior;  // one range when there is a budget
      double t_in, t_out;
      clip_line(P0, lF, 0.0, bil_hi_x, bil_hi_y, t_in, t_out);
      const int k_lo = static_cast<int>(std::ceil((std::max(t_a, t_in + 2.0 * step) - t_a) / step - 1e-9));
      const int k_hi = static_cast<int>(std::floor((std::min(t_b, t_out - 2.0 * step) - t_a) / step + 1e-9));
      if (k_hi - k_lo < 2 || k_hi - k_lo + 5 > max_positions) {
        ++st.failed_out_of_image;
        last_ref[idx] = retry_until;  // back off (prior or not): it would fail again next frame
        continue;
      }
      const float* ref_data = g.frame->image_f.ptr<float>();
      const std::size_t ref_stride = g.frame->image_f.step1();
      const int n_pos = k_hi - k_lo + 1;
      {
        const double t0 = t_a + (k_lo - 2) * step;
        const double sx = lF.x() * step, sy = lF.y() * step;
        double x = P0.x() + t0 * lF.x(), y = P0.y() + t0 * lF.y();
        for (int i = 0; i < n_pos + 4; ++i, x += sx, y += sy) {
          // Clamp guards the last ulp of the incremental walk; the interval is inside by construction.
          fs[i] = bilinear_f(ref_data, ref_stride, static_cast<float>(std::clamp(x, 0.0, bil_hi_x)),
                             static_cast<float>(std::clamp(y, 0.0, bil_hi_y)));
        }
      }
      int kb = 0;
      float eb = std::numeric_limits<float>::max();
      for (int k = 0; k < n_pos; ++k) {
        const float e0 = fs[k] - kv[0], e1 = fs[k + 1] - kv[1], e2 = fs[k + 2] - kv[2], e3 = fs[k + 3] - kv[3],
                    e4 = fs[k + 4] - kv[4];
        const float e = e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3 + e4 * e4;
        ssd[k] = e;
        if (e < eb) eb = e, kb = k;
      }
      float e_second = std::numeric_limits<float>::max();
      for (int k = 0; k < n_pos; ++k) {
        if ((k < kb - 1 || k > kb + 1) && ssd[k] < e_second) e_second = ssd[k];
      }
      if (eb > ssd_max) {
        ++st.failed_match_error;
        if (!prior) last_ref[idx] = retry_until;  // back off: no new try for a few frames
        if (prior) {
          validity[idx] = static_cast<std::int16_t>(validity[idx] - o.validity_decrement);
          if (validity[idx] <= 0) {
            drop(idx);
            ++st.dropped;
          }
        }
        continue;
      }
      if (e_second < static_cast<float>(o.min_match_distinctiveness) * eb) {
        ++st.failed_ambiguous;
        if (!prior) last_ref[idx] = retry_until;  // back off: no new try for a few frames
        continue;
      }
      // The minimum must lie inside the searched interval: at either end the true match may be
      // just beyond it (outside the prior's +-2 sigma, or past the image border).
      if (kb == 0 || kb + 1 == n_pos) {
        ++st.failed_at_search_end;
        last_ref[idx] = retry_until;  // back off (prior or not): it would fail again next frame
        // With a prior the SSD still falls at the end of its +-2 sigma interval: the image
        // contradicts the hypothesis (a wrong first match, e.g. a far depth on a near trunk, whose
        // short search interval never contains the true match). Counted like a failed match, so
        // such hypotheses die instead of surviving on variance inflation alone.
        if (prior && penalise(idx)) ++st.dropped;
        continue;
      }
      double off = 0.0;
      {
        const double em = ssd[kb - 1], ep = ssd[kb + 1], den = em - 2.0 * eb + ep;
        if (den > 1e-9) off = std::clamp(0.5 * (em - ep) / den, -0.5, 0.5);
      }
      const Eigen::Vector2d q_best = P0 + (t_a + (k_lo + kb + off) * step) * lF;
      const double d_obs = d_of(q_best);
      if (!(d_obs >= d_min_global && d_obs <= best_d_hi)) {
        ++st.failed_out_of_range;
        if (!prior) last_ref[idx] = retry_until;  // back off: no new try for a few frames
        continue;
      }

      // ---- Observation variance: alpha^2 (geometric + photometric + quantisation). ----
      const double z_obs = A.z() + g.B.z() * d_obs;
      const Eigen::Vector2d dp_dd = (g.B.head<2>() - q_best * g.B.z()) / z_obs;
      const double dlam_dd = std::abs(lF.dot(dp_dd));  // reference pixels per unit inverse depth
      const double alpha = scale / std::max(dlam_dd, 1e-12);
      double gp2 = 0.0;
      for (int m = 1; m < 5; ++m) gp2 += (kv[m] - kv[m - 1]) * (kv[m] - kv[m - 1]);
      gp2 /= 4.0 * sp * sp;
      const double var_obs = observation_variance(alpha, o.epipolar_line_sigma_px, g2, gl, o.image_noise_sigma,
                                                  std::max(gp2, 1e-6), o.disparity_quantisation_var_px2);

      out.age_frames_sum += g.age;
      out.age_s_sum += 1e-9 * static_cast<double>(t_ns - g.frame->t_ns);
      ++out.age_count;
      st.max_reference_age_frames = std::max(st.max_reference_age_frames, g.age);
      last_ref[idx] = static_cast<std::int32_t>(g.frame->id);

      if (!prior) {
        if (var_obs > max_var) {
          ++st.failed_uncertain;
        if (!prior) last_ref[idx] = retry_until;  // back off: no new try for a few frames
          continue;
        }
        inv[idx] = static_cast<float>(d_obs);
        var[idx] = static_cast<float>(var_obs);
        validity[idx] = static_cast<std::int16_t>(o.validity_initial);
        ++out.valid_delta;
        ++st.new_hypotheses;
        continue;
      }
      const InverseDepth est_p{d_p, var_p}, est_o{d_obs, var_obs};
      if (!compatible(est_p, est_o, o.fusion_compatibility_sigmas)) {
        ++st.failed_incompatible;
        const double inflated = var_p * o.incompatible_variance_factor;
        // A match outside the prior's compatibility region contradicts the hypothesis as much as
        // a failed match does (validity decrement), besides the LSD variance growth.
        if (penalise(idx)) {
          ++st.dropped;
        } else if (inflated > max_var) {
          drop(idx);
          ++st.dropped;
        } else {
          var[idx] = static_cast<float>(inflated);
        }
        continue;
      }
      const InverseDepth fused = fuse(est_p, est_o);
      inv[idx] = static_cast<float>(fused.d);
      var[idx] = static_cast<float>(fused.var);
      validity[idx] = static_cast<std::int16_t>(std::min(validity[idx] + o.validity_increment, o.validity_max));
      ++st.fused;
    }
    };

  // A creation budget makes each candidate depend on the ones before it (the budget runs out
  // part-way): one range, in order. Without one, fixed ranges on OpenCV's pool; the map is the
  // same bit for bit however many threads run them.
  const std::size_t n_chunks = budget > 0 || n_cand < 2 * kMinCandidatesPerChunk
                                   ? 1
                                   : std::min<std::size_t>(kObserveChunks, n_cand / kMinCandidatesPerChunk);
  s.observe_chunks.resize(std::max<std::size_t>(s.observe_chunks.size(), n_chunks));
  for (std::size_t c = 0; c < n_chunks; ++c) s.observe_chunks[c].reset();
  const auto chunk_begin = [&](std::size_t c) { return n_cand * c / n_chunks; };
  if (n_chunks == 1) {
    observe_range(0, n_cand, s.observe_chunks[0]);
  } else {
    cv::parallel_for_(
        cv::Range(0, static_cast<int>(n_chunks)),
        [&](const cv::Range& r) {
          for (int c = r.start; c < r.end; ++c) {
            const auto cu = static_cast<std::size_t>(c);
            observe_range(chunk_begin(cu), chunk_begin(cu + 1), s.observe_chunks[cu]);
          }
        },
        static_cast<double>(n_chunks));
  }
  double age_frames_sum = 0.0, age_s_sum = 0.0;
  std::size_t age_count = 0;
  for (std::size_t c = 0; c < n_chunks; ++c) {
    const ObserveChunk& ch = s.observe_chunks[c];
    add_counts(st, ch.stats);
    age_frames_sum += ch.age_frames_sum;
    age_s_sum += ch.age_s_sum;
    age_count += ch.age_count;
    s.valid = static_cast<std::size_t>(static_cast<std::int64_t>(s.valid) + ch.valid_delta);
  }
  if (age_count > 0) {
    st.mean_reference_age_frames = age_frames_sum / static_cast<double>(age_count);
    st.mean_reference_age_s = age_s_sum / static_cast<double>(age_count);
  }
  st.valid_after = s.valid;
  return st;
}

}  // namespace mav::semidense::detail
