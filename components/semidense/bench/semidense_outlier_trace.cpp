// Where do the gross depth outliers come from? Runs the semi-dense map over a rendered forest
// flight with TRUE poses and the VO's order of calls (a keyframe frame is propagated into, not
// observed; every other frame is observed; regularize() after both), and tags every pixel that
// is grossly wrong (|z_est - z_true| > 25 % of z_true) by the stage that made it so:
//   stereo   - a new hypothesis (no estimate before observe()) that is already gross;
//   fusion   - a good estimate turned gross by an observe() fusion;
//   regular. - a good estimate turned gross by regularize();
//   propag.  - a good estimate of the old keyframe that is gross right after propagation
//              (occlusion / collision / wrong pixel);
// a gross pixel of the old keyframe keeps its tag through propagation (carried).
// At each keyframe change the map as it was (what `mav eval vo` scores) is broken down by tag:
// count and squared error in [1,5] and [5,10] m. Run by hand:
//   semidense_outlier_trace [--width 640] [--duration 5] [--keyframe-every 8] [--png-prefix P]
//     [--contradiction-decrement 5] [--occlusion-sweep 48] [--footprint-occlusion]
// TRACE_KF=<kf> lists the gross [1,5] m pixels of that keyframe when it is scored.
#include <CLI/CLI.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../tests/forest_sequence.hpp"
#include "mav_world/top_down.hpp"

namespace {

namespace st = mav::semidense::testing;
enum Tag : std::uint8_t { kNone = 0, kGood, kStereo, kFusion, kRegular, kPropag, kTagCount };
const char* kTagName[kTagCount] = {"none", "good", "stereo", "fusion", "regularize", "propagate"};

bool gross(float d, float z_true) {
  if (!(d > 0.0f)) return false;
  if (!std::isfinite(z_true)) return true;  // an estimate on the sky
  return std::abs(1.0 / d - z_true) > 0.25 * z_true;
}

/// Statistics of the near (true depth in [1,5] m) pixels made gross by a stage.
struct NearGross {
  std::size_t n = 0, too_far = 0, at_edge = 0, rel_sigma_over_10 = 0, est_over_10m = 0;
  double sum_ratio = 0.0;
};
NearGross g_near[kTagCount];

bool at_depth_edge(const cv::Mat& z, int i, int rad, double ratio) {
  const int w = z.cols, r = i / w, c = i % w;
  double lo = 1e9, hi = 0.0;
  for (int rr = std::max(r - rad, 0); rr <= std::min(r + rad, z.rows - 1); ++rr) {
    for (int cc = std::max(c - rad, 0); cc <= std::min(c + rad, w - 1); ++cc) {
      const double v = std::isfinite(z.at<float>(rr, cc)) ? z.at<float>(rr, cc) : 1000.0;
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  return hi > ratio * lo;
}

/// Updates the tags after an observe() or regularize() of the same keyframe.
void retag(const cv::Mat& inv, const cv::Mat& z, cv::Mat& tags, Tag became, const cv::Mat* var = nullptr) {
  for (int i = 0; i < static_cast<int>(inv.total()); ++i) {
    const float d = inv.ptr<float>()[i];
    std::uint8_t& t = tags.ptr<std::uint8_t>()[i];
    if (d != d) {
      t = kNone;
      continue;
    }
    const bool g = gross(d, z.ptr<float>()[i]);
    const std::uint8_t before = t;
    if (!g) {
      t = kGood;
    } else if (t == kNone) {
      t = kStereo;
    } else if (t == kGood) {
      t = became;
    }  // else: gross before, keeps its tag
    const float zt = z.ptr<float>()[i];
    if (g && t != before && zt >= 1.0f && zt <= 5.0f) {
      NearGross& ng = g_near[t];
      ++ng.n;
      ng.too_far += 1.0 / d > zt;
      ng.at_edge += at_depth_edge(z, i, 3, 1.25);
      ng.est_over_10m += 1.0 / d > 10.0;
      ng.sum_ratio += 1.0 / d / zt;
      if (var) ng.rel_sigma_over_10 += std::sqrt(var->ptr<float>()[i]) / d > 0.1f;
    }
  }
}

struct ByValidity {
  std::size_t n[4] = {}, n15[4] = {}, n510[4] = {};
  double sq15[4] = {}, sq510[4] = {};
};
ByValidity g_val;  // validity <= 5, <= 10, <= 20, > 20 at scoring

struct Breakdown {
  std::array<std::size_t, kTagCount> n{}, n15{}, n510{};
  std::array<double, kTagCount> sq15{}, sq510{};
  std::size_t valid = 0, total = 0;
};

void account_validity(const cv::Mat& inv, const cv::Mat& val, const cv::Mat& z) {
  for (int i = 0; i < static_cast<int>(inv.total()); ++i) {
    const float d = inv.ptr<float>()[i];
    if (d != d) continue;
    const int v = val.ptr<std::int16_t>()[i];
    const int k = v <= 5 ? 0 : v <= 10 ? 1 : v <= 20 ? 2 : 3;
    ++g_val.n[k];
    const double zt = z.ptr<float>()[i];
    if (!std::isfinite(zt)) continue;
    const double e = 1.0 / d - zt;
    if (zt >= 1.0 && zt <= 5.0) ++g_val.n15[k], g_val.sq15[k] += e * e;
    if (zt > 5.0 && zt <= 10.0) ++g_val.n510[k], g_val.sq510[k] += e * e;
  }
}

void account(const cv::Mat& inv, const cv::Mat& z, const cv::Mat& tags, Breakdown& b) {
  b.total += inv.total();
  for (int i = 0; i < static_cast<int>(inv.total()); ++i) {
    const float d = inv.ptr<float>()[i];
    if (d != d) continue;
    ++b.valid;
    const int t = tags.ptr<std::uint8_t>()[i];
    ++b.n[t];
    const double zt = z.ptr<float>()[i];
    if (!std::isfinite(zt)) continue;
    const double e = 1.0 / d - zt;
    if (zt >= 1.0 && zt <= 5.0) ++b.n15[t], b.sq15[t] += e * e;
    if (zt > 5.0 && zt <= 10.0) ++b.n510[t], b.sq510[t] += e * e;
  }
}

}  // namespace

int main(int argc, char** argv) {
  st::ForestRun run;
  run.width = 640;
  run.duration_s = 5.0;
  int keyframe_every = 8;
  std::string png_prefix;
  CLI::App app{"stage that creates the gross outliers of the semi-dense map (true poses)"};
  app.add_option("--width", run.width, "image width, px");
  app.add_option("--duration", run.duration_s, "flight time, s");
  app.add_option("--keyframe-every", keyframe_every, "frames per keyframe");
  app.add_option("--seed", run.forest_seed, "forest seed");
  app.add_option("--contradiction-decrement", run.options.validity_decrement_contradicted, "validity lost when contradicted");
  app.add_option("--occlusion-sweep", run.options.occlusion_radius_px, "silhouette sweep occlusion walk, px (0: off)");
  app.add_flag("--footprint-occlusion", run.options.propagation_footprint_occlusion, "footprint z-buffer occlusion test");
  app.add_option("--png-prefix", png_prefix, "write <prefix><kf>.png: gross pixels coloured by stage");
  CLI11_PARSE(app, argc, argv);
  run.height = run.width * 3 / 4;
  run.f_px = run.width / 1.6;
  const st::ForestFrames fr = st::render_forest(run);
  mav::semidense::KeyframeDepthMap map(fr.K, run.options);
  map.start_keyframe(fr.images[0], fr.t_ns[0]);
  cv::Mat tags(fr.images[0].size(), CV_8UC1, cv::Scalar(kNone));
  std::size_t kf = 0;
  Breakdown all;
  const int n = static_cast<int>(fr.images.size()) - 1;
  for (int i = 1; i <= n; ++i) {
    const Eigen::Isometry3d T = fr.T_world_cam[i].inverse() * fr.T_world_cam[kf];
    if (i % keyframe_every == 0) {
      // Scored state of the old keyframe.
      if (kf > 0) {
        Breakdown one;
        account(map.inv_depth(), fr.depths[kf], tags, one);
        account(map.inv_depth(), fr.depths[kf], tags, all);
        account_validity(map.inv_depth(), map.validity(), fr.depths[kf]);
        if (std::getenv("TRACE_KF") && std::atoi(std::getenv("TRACE_KF")) == static_cast<int>(kf)) {
          const cv::Mat& inv = map.inv_depth();
          for (int k = 0; k < static_cast<int>(inv.total()); ++k) {
            const float d = inv.ptr<float>()[k], zt = fr.depths[kf].ptr<float>()[k];
            if (d == d && zt >= 1.0f && zt <= 5.0f && gross(d, zt)) {
              std::printf("  px %3d %3d true %.2f est %.2f rel_sigma %.3f validity %d tag %s\n", k % inv.cols, k / inv.cols, zt, 1.0 / d,
                          std::sqrt(map.inv_depth_var().ptr<float>()[k]) / d, map.validity().ptr<std::int16_t>()[k],
                          kTagName[tags.ptr<std::uint8_t>()[k]]);
            }
          }
        }
        std::printf("kf %3zu: [1,5] sq stereo %7.1f propag %7.1f regular %7.1f good %6.1f | [5,10] stereo %7.1f propag %7.1f regular %7.1f\n",
                    kf, one.sq15[kStereo], one.sq15[kPropag], one.sq15[kRegular], one.sq15[kGood], one.sq510[kStereo],
                    one.sq510[kPropag], one.sq510[kRegular]);
      }
      if (!png_prefix.empty()) {
        cv::Mat vis;
        cv::cvtColor(map.keyframe_image(), vis, cv::COLOR_GRAY2BGR);
        const cv::Vec3b col[kTagCount] = {{0, 0, 0}, {0, 160, 0}, {0, 0, 255}, {255, 0, 255}, {0, 255, 255}, {255, 0, 0}};
        for (int k = 0; k < static_cast<int>(tags.total()); ++k) {
          const int t = tags.ptr<std::uint8_t>()[k];
          if (t != kNone) vis.ptr<cv::Vec3b>()[k] = col[t];
        }
        mav::world::write_png(png_prefix + std::to_string(kf) + ".png", vis);  // temporary, then a rename
      }
      if (std::getenv("TRACE_ROW") && kf == static_cast<std::size_t>(std::atoi(std::getenv("TRACE_KF_OLD")))) {
        const int row = std::atoi(std::getenv("TRACE_ROW"));
        for (int c = 430; c < 480; ++c) {
          std::printf("  c %d est %.2f true %.2f val %d\n", c, 1.0 / map.inv_depth().at<float>(row, c), fr.depths[kf].at<float>(row, c),
                      map.validity().at<std::int16_t>(row, c));
        }
      }
      // Propagate the old tags with the same geometry as the map (nearest pixel).
      const cv::Mat inv0 = map.inv_depth().clone();
      cv::Mat carried(tags.size(), CV_8UC1, cv::Scalar(kNone));
      for (int r = 0; r < inv0.rows; ++r) {
        for (int c = 0; c < inv0.cols; ++c) {
          const float d = inv0.at<float>(r, c);
          if (!(d > 0.0f)) continue;
          const Eigen::Vector3d p0((c - fr.K.cx) / fr.K.fx / d, (r - fr.K.cy) / fr.K.fy / d, 1.0 / d);
          const Eigen::Vector3d p1 = T * p0;
          if (p1.z() <= 0.0) continue;
          const long c1 = std::lround(fr.K.fx * p1.x() / p1.z() + fr.K.cx), r1 = std::lround(fr.K.fy * p1.y() / p1.z() + fr.K.cy);
          if (c1 < 0 || r1 < 0 || c1 >= inv0.cols || r1 >= inv0.rows) continue;
          const std::uint8_t t0 = tags.at<std::uint8_t>(r, c);
          std::uint8_t& t1 = carried.at<std::uint8_t>(static_cast<int>(r1), static_cast<int>(c1));
          if (t0 != kGood && t0 != kNone) t1 = t0;
          else if (t1 == kNone) t1 = kGood;
        }
      }
      map.propagate_to_new_keyframe(fr.images[i], fr.t_ns[i], T);
      kf = static_cast<std::size_t>(i);
      tags = carried;
      retag(map.inv_depth(), fr.depths[kf], tags, kPropag, &map.inv_depth_var());
      // Pixels gross now whose every source was good: made gross by propagation.
    } else {
      map.observe(fr.images[i], fr.t_ns[i], T);
      retag(map.inv_depth(), fr.depths[kf], tags, kFusion, &map.inv_depth_var());
    }
    map.regularize();
    retag(map.inv_depth(), fr.depths[kf], tags, kRegular, &map.inv_depth_var());
  }
  double tot15 = 0, tot510 = 0;
  std::size_t n15 = 0, n510 = 0;
  for (int t = 1; t < kTagCount; ++t) tot15 += all.sq15[t], tot510 += all.sq510[t], n15 += all.n15[t], n510 += all.n510[t];
  std::printf("scored keyframes: coverage %.3f, RMSE [1,5] %.3f m (n %zu), [5,10] %.3f m (n %zu)\n",
              double(all.valid) / double(all.total), std::sqrt(tot15 / n15), n15, std::sqrt(tot510 / n510), n510);
  for (int t = 1; t < kTagCount; ++t) {
    std::printf("  %-10s n %7zu | [1,5] n %6zu sq %8.1f (%.0f %%) | [5,10] n %6zu sq %8.1f (%.0f %%)\n", kTagName[t], all.n[t],
                all.n15[t], all.sq15[t], 100 * all.sq15[t] / tot15, all.n510[t], all.sq510[t], 100 * all.sq510[t] / tot510);
  }
  for (int k = 0; k < 4; ++k) {
    std::printf("validity class %d: n %zu | [1,5] n %zu rmse %.3f | [5,10] n %zu rmse %.3f\n", k, g_val.n[k], g_val.n15[k],
                std::sqrt(g_val.sq15[k] / std::max<std::size_t>(g_val.n15[k], 1)), g_val.n510[k],
                std::sqrt(g_val.sq510[k] / std::max<std::size_t>(g_val.n510[k], 1)));
  }
  std::printf("near (true [1,5] m) pixels turned gross, at the moment they did:\n");
  for (int t = 2; t < kTagCount; ++t) {
    const NearGross& g = g_near[t];
    std::printf("  %-10s n %6zu too far %6zu (est > 10 m %6zu) at 7x7 depth edge %6zu rel sigma > 10 %% %6zu mean est/true %.2f\n",
                kTagName[t], g.n, g.too_far, g.est_over_10m, g.at_edge, g.rel_sigma_over_10, g.n ? g.sum_ratio / g.n : 0.0);
  }
  return 0;
}
