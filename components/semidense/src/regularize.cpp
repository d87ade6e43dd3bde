// regularize(): the seed's edge-preserving smoothing (Sec. IV-A "Mapping"): each inverse depth
// becomes the inverse-variance weighted mean of the 3x3 neighbours (itself included) that are
// statistically compatible with it,
//     (d_n - d)^2 <= k^2 (s_n^2 + s^2),     d <- sum(d_n / s_n^2) / sum(1 / s_n^2),
// so a tree edge (3 m against 8 m) is never blurred. The variance is kept: the neighbours are
// not independent observations of this pixel, and shrinking it every frame would make the map
// over-confident. Then three removals, all decided on the map as it was before the call:
//  - isolated: fewer than min_valid_neighbours valid 8-neighbours;
//  - outlier: >= 4 valid neighbours of which fewer than min_compatible_neighbours agree;
//  - foreground fattening: the 5-sample window straddles an occluding contour, and the contour
//    moves with the foreground, so background pixels up to 2 samples from a tree's silhouette
//    take the tree's depth. Pixels that are nearer by depth_jump_ratio than a valid pixel within
//    fattening_radius_px (the band where the window reached across the contour) are removed.
//
// Speed: the planes are copied once into NaN-padded buffers so the 3x3 loop over the valid
// pixels has no bounds tests and no branches (invalid neighbours have weight 0 and fail every
// comparison).
#include <algorithm>
#include <cmath>

#include "map_state.hpp"

namespace mav::semidense::detail {

namespace {
/// Row bands of the smoothing pass on OpenCV's pool, and the fewest rows worth a band.
constexpr int kRegularizeBands = 8;
constexpr int kMinRowsPerBand = 16;
}  // namespace

std::size_t regularize_map(MapState& s) {
  const int w = s.inv_depth.cols, h = s.inv_depth.rows;
  const int W = w + 2;  // padded row length
  const DepthMapOptions& o = s.opt;
  const float nan = MapState::kNaN;

  // Padded copies: inverse depth (NaN outside), variance (NaN outside), inverse variance (0
  // where invalid).
  s.pad_d.assign(static_cast<std::size_t>(W) * (h + 2), nan);
  s.pad_v.assign(static_cast<std::size_t>(W) * (h + 2), nan);
  s.pad_iv.assign(static_cast<std::size_t>(W) * (h + 2), 0.0f);
  for (int r = 0; r < h; ++r) {
    const float* d = s.inv_depth.ptr<float>(r);
    const float* v = s.inv_var.ptr<float>(r);
    float* pd = &s.pad_d[static_cast<std::size_t>(r + 1) * W + 1];
    float* pv = &s.pad_v[static_cast<std::size_t>(r + 1) * W + 1];
    float* piv = &s.pad_iv[static_cast<std::size_t>(r + 1) * W + 1];
    for (int c = 0; c < w; ++c) {
      pd[c] = d[c];
      pv[c] = v[c];
      piv[c] = d[c] == d[c] ? 1.0f / std::max(v[c], 1e-20f) : 0.0f;
    }
  }
  const float k2 = static_cast<float>(o.regularize_compatibility_sigmas * o.regularize_compatibility_sigmas);
  const float jump = static_cast<float>(o.depth_jump_ratio);
  const int min_valid = o.min_valid_neighbours, min_compat = o.min_compatible_neighbours;
  std::vector<int>& to_remove = s.candidates_scratch;
  std::vector<int>& far_edge = s.far_edge_scratch;
  to_remove.clear();
  far_edge.clear();
  const float* PD = s.pad_d.data();
  const float* PV = s.pad_v.data();
  const float* PIV = s.pad_iv.data();
  const std::ptrdiff_t offs[9] = {-W - 1, -W, -W + 1, -1, 0, 1, W - 1, W, W + 1};

  // Rows [r_begin, r_end) into their own lists: each pixel is written from the padded copy
  // only, so row bands can run on several threads; the lists are joined in row order, which
  // makes the result the same bit for bit as one pass.
  const auto smooth_rows = [&](int r_begin, int r_end, std::vector<int>& remove_out, std::vector<int>& far_out) {
    for (int r = r_begin; r < r_end; ++r) {
      const std::size_t centre_row = static_cast<std::size_t>(r + 1) * W + 1;
      float* out = s.inv_depth.ptr<float>(r);  // written in place: reads use the padded copy
      for (int c = 0; c < w; ++c) {
        const std::size_t pc = centre_row + c;
        const float d = PD[pc];
        if (d != d) continue;
        const float var = PV[pc];
        float sum_w = 0.0f, sum_wd = 0.0f;
        int n_valid = 0, n_compat = 0;
        bool nearer = false;
        for (const std::ptrdiff_t off : offs) {  // unrolled; no bounds tests thanks to the padding
          const float dn = PD[pc + off], ivn = PIV[pc + off];
          const float diff = dn - d;
          const bool ok = diff * diff <= k2 * (PV[pc + off] + var);  // false when dn is NaN
          const bool valid = ivn > 0.0f;
          n_valid += valid;
          n_compat += ok;
          sum_w += ok ? ivn : 0.0f;
          sum_wd += ok ? ivn * dn : 0.0f;
          nearer |= valid & !ok & (dn > jump * d);
        }
        --n_valid, --n_compat;  // the pixel itself was counted (valid, compatible with itself)
        const int i = r * w + c;
        if (n_valid < min_valid || (n_valid >= 4 && n_compat < min_compat)) {
          remove_out.push_back(i);
          continue;
        }
        if (nearer) far_out.push_back(i);
        if (sum_w > 0.0f && std::isfinite(sum_w)) out[c] = sum_wd / sum_w;
      }
    }
  };
  const int n_bands = h >= 2 * kMinRowsPerBand ? std::min(kRegularizeBands, h / kMinRowsPerBand) : 1;
  if (n_bands == 1) {
    smooth_rows(0, h, to_remove, far_edge);
  } else {
    s.band_remove.resize(static_cast<std::size_t>(n_bands));
    s.band_far_edge.resize(static_cast<std::size_t>(n_bands));
    const auto band_begin = [&](int b) { return h * b / n_bands; };
    cv::parallel_for_(
        cv::Range(0, n_bands),
        [&](const cv::Range& range) {
          for (int b = range.start; b < range.end; ++b) {
            auto& rm = s.band_remove[static_cast<std::size_t>(b)];
            auto& fe = s.band_far_edge[static_cast<std::size_t>(b)];
            rm.clear();
            fe.clear();
            smooth_rows(band_begin(b), band_begin(b + 1), rm, fe);
          }
        },
        static_cast<double>(n_bands));
    for (int b = 0; b < n_bands; ++b) {
      const auto& rm = s.band_remove[static_cast<std::size_t>(b)];
      const auto& fe = s.band_far_edge[static_cast<std::size_t>(b)];
      to_remove.insert(to_remove.end(), rm.begin(), rm.end());
      far_edge.insert(far_edge.end(), fe.begin(), fe.end());
    }
  }
  // Foreground fattening: around each far-side contour pixel, nearer pixels within the radius
  // (compared with the depths before smoothing, from the padded copy).
  const int rad = o.fattening_radius_px;
  if (rad > 0) {
    for (const int i : far_edge) {
      const int r = i / w, c = i % w;
      const float d_far = PD[static_cast<std::size_t>(r + 1) * W + c + 1];
      for (int rr = std::max(r - rad, 0); rr <= std::min(r + rad, h - 1); ++rr) {
        const float* row = PD + static_cast<std::size_t>(rr + 1) * W + 1;
        for (int cc = std::max(c - rad, 0); cc <= std::min(c + rad, w - 1); ++cc) {
          if (row[cc] > jump * d_far) to_remove.push_back(rr * w + cc);  // false for NaN
        }
      }
    }
  }
  std::size_t removed = 0;
  float* inv = s.inv_depth.ptr<float>();
  for (const int i : to_remove) {
    if (inv[i] != inv[i]) continue;  // listed twice
    s.invalidate(i);
    ++removed;
  }
  return removed;
}

}  // namespace mav::semidense::detail
