#include "mav_mapper/multi_hypothesis_map.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "mav_files/atomic_file.hpp"
#include "octree_ops.hpp"
#include "scratch_grid.hpp"

// How one depth map goes into the three trees (the budget: 640x480 in <= 15 ms for all three).
//
// 1. Endpoints. Each valid pixel gives three depths along its one ray (Sec. IV-C); each endpoint
//    (clipped at max_range_m, a ground or clipped end marking no hit) is snapped to its voxel in
//    the scratch grid. A cell's bits 0-2 say "endpoint of hypothesis h", bits 3-5 "hit in h". The
//    first endpoint of any hypothesis in a cell queues one ray, so a voxel that is the end of
//    several pixels and of several hypotheses is cast once.
// 2. Rays. The endpoint bits of each queued cell become its ray's mask and are cleared; the ray
//    (OctoMap's computeRayKeys from the camera to the voxel centre, the voxel itself excluded)
//    ORs the mask into every cell it passes: bits 0-2 now mean "passed in h".
// 3. Trees. One sweep of the grid in Morton order: per hypothesis a hit bit gives a hit update,
//    else a passed bit a miss (occupied wins within a frame, as in insertPointCloud); each tree
//    is updated by a BatchUpdater, which descends only below the node shared with the previous
//    voxel and finishes inner nodes (max of children, pruning) as it leaves them.

namespace mav::mapper {

namespace {

constexpr std::uint8_t end_bit(int h) { return static_cast<std::uint8_t>(1u << h); }
constexpr std::uint8_t hit_bit(int h) { return static_cast<std::uint8_t>(1u << (3 + h)); }
constexpr std::uint8_t kEndBits = 0x07;

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

std::unique_ptr<octomap::OcTree> make_tree(const MapperOptions& o) {
  auto t = std::make_unique<octomap::OcTree>(o.resolution_m);
  t->setProbHit(o.prob_hit);
  t->setProbMiss(o.prob_miss);
  t->setClampingThresMin(o.clamping_min);
  t->setClampingThresMax(o.clamping_max);
  return t;
}

int grid_half_extent(const MapperOptions& o) {
  // A ray never leaves max_range_m around the camera; one voxel of margin on each side for the
  // camera's own position within its voxel and the clipped endpoints' rounding.
  return static_cast<int>(std::ceil(o.max_range_m / o.resolution_m)) + 2;
}

}  // namespace

struct MultiHypothesisMap::Scratch {
  explicit Scratch(int half_extent) : grid(half_extent) {}
  struct Cast {
    octomap::OcTreeKey key;
    std::uint32_t cell;
    std::uint8_t mask;
  };
  detail::ScratchGrid grid;
  /// Pixels whose endpoint of hypothesis h is a hit in each cell (saturating); zeroed again per
  /// frame through `casts`, so only touched cells cost.
  std::vector<std::array<std::uint8_t, kHypothesisCount>> support;
  std::vector<Cast> casts;
  octomap::KeyRay ray;
};

MultiHypothesisMap::MultiHypothesisMap(const MapperOptions& options) : options_(options) {
  options_.validate();
  for (auto& t : trees_) t = make_tree(options_);
  scratch_ = std::make_unique<Scratch>(grid_half_extent(options_));
  scratch_->support.assign(scratch_->grid.bytes(), {0, 0, 0});
}

MultiHypothesisMap::~MultiHypothesisMap() = default;
MultiHypothesisMap::MultiHypothesisMap(MultiHypothesisMap&&) noexcept = default;
MultiHypothesisMap& MultiHypothesisMap::operator=(MultiHypothesisMap&&) noexcept = default;

InsertStats MultiHypothesisMap::insert(const DepthFrame& f) {
  if (const std::string bad = check_depth_frame(f); !bad.empty()) {
    throw std::invalid_argument("MultiHypothesisMap::insert: depth frame refused: " + bad);
  }
  const auto t_start = std::chrono::steady_clock::now();
  if (!options_.memory) clear();
  InsertStats st;
  const octomap::OcTree& t0 = *trees_[0];
  const Eigen::Vector3d o = f.T_world_cam.translation();
  octomap::OcTreeKey origin_key;
  if (!t0.coordToKeyChecked(o.x(), o.y(), o.z(), origin_key)) return st;
  ++frames_inserted_;
  Scratch& s = *scratch_;
  s.grid.recentre(origin_key);
  s.casts.clear();

  // 1. Endpoints.
  const Eigen::Matrix3d R = f.T_world_cam.linear();
  const double max_r = options_.max_range_m, min_r = options_.min_range_m, ground_z = options_.min_point_height_w_m;
  const int stride = options_.pixel_stride;
  for (int v = 0; v < f.height; v += stride) {
    const float* mu_row = f.inv_depth_per_m.ptr<float>(v);
    const float* var_row = f.inv_depth_var.ptr<float>(v);
    const double b = (v - f.cy_px) / f.fy_px;
    const Eigen::Vector3d row_dir = R.col(1) * b + R.col(2);
    for (int u = 0; u < f.width; u += stride) {
      const float mu = mu_row[u], var = var_row[u];
      // !(x > 0) also holds for NaN: one test rejects "no estimate" in both encodings (0, NaN).
      if (!(mu > 0.0f) || !(var > 0.0f) || !std::isfinite(mu) || !std::isfinite(var)) continue;
      ++st.pixels_used;
      const double a = (u - f.cx_px) / f.fx_px;
      const Eigen::Vector3d dir = row_dir + R.col(0) * a;  // world ray per metre of depth (camera z)
      const double range_per_depth = std::sqrt(a * a + b * b + 1.0);
      const double m = mu, sigma = std::sqrt(static_cast<double>(var));
      const double depth_m[kHypothesisCount] = {1.0 / m, 1.0 / (m + sigma),
                                                m - sigma > 0.0 ? 1.0 / (m - sigma)
                                                                : std::numeric_limits<double>::infinity()};
      for (int h = 0; h < kHypothesisCount; ++h) {
        const double range = depth_m[h] * range_per_depth;
        if (range < min_r) continue;
        Eigen::Vector3d p;
        bool hit = false;
        if (range > max_r) {
          p = o + dir * (max_r / range_per_depth);  // free up to max range, no hit
        } else {
          p = o + dir * depth_m[h];
          hit = p.z() >= ground_z;  // ground ends clear free space but are no obstacle
        }
        octomap::OcTreeKey k;
        if (!t0.coordToKeyChecked(p.x(), p.y(), p.z(), k) || !s.grid.contains(k)) continue;
        const std::uint32_t idx = s.grid.index(k);
        std::uint8_t& cell = s.grid[idx];
        if ((cell & kEndBits) == 0) s.casts.push_back({k, idx, 0});
        if ((cell & end_bit(h)) == 0) ++st.unique_endpoints[static_cast<std::size_t>(h)];
        cell = static_cast<std::uint8_t>(cell | end_bit(h));
        if (hit) {
          std::uint8_t& n = s.support[idx][static_cast<std::size_t>(h)];
          if (n < 255) ++n;
        }
      }
    }
  }
  // A hit counts when enough pixels end in the voxel: a surface seen from range r covers about
  // (f res / (r stride))^2 pixels of a voxel, and a semi-dense map observes a fraction of them;
  // a few pixels ending close to the camera are a stereo outlier (they would stop the vehicle as
  // a ghost obstacle in its path), while at 10 m one pixel is a voxel's worth.
  const double footprint_px = f.fx_px * options_.resolution_m / stride;
  for (const Scratch::Cast& c : s.casts) {
    std::array<std::uint8_t, kHypothesisCount>& n = s.support[c.cell];
    const octomap::point3d centre = t0.keyToCoord(c.key);
    const double r = std::max((Eigen::Vector3d(centre.x(), centre.y(), centre.z()) - o).norm(), options_.resolution_m);
    const double needed = std::max(1.0, std::ceil(options_.min_hit_support_fraction * (footprint_px / r) * (footprint_px / r)));
    for (int h = 0; h < kHypothesisCount; ++h) {
      const std::uint8_t count = n[static_cast<std::size_t>(h)];
      if (count == 0) continue;
      if (count >= std::min(needed, 255.0)) {
        s.grid[c.cell] = static_cast<std::uint8_t>(s.grid[c.cell] | hit_bit(h));
      } else {
        ++st.unsupported_hits[static_cast<std::size_t>(h)];
      }
    }
    n = {0, 0, 0};
  }
  st.endpoints_ms = ms_since(t_start);

  // 2. Rays.
  const auto t_rays = std::chrono::steady_clock::now();
  for (Scratch::Cast& c : s.casts) {
    c.mask = static_cast<std::uint8_t>(s.grid[c.cell] & kEndBits);
    s.grid[c.cell] = static_cast<std::uint8_t>(s.grid[c.cell] & ~kEndBits);
  }
  const octomap::point3d origin(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
  for (const Scratch::Cast& c : s.casts) {
    if (!t0.computeRayKeys(origin, t0.keyToCoord(c.key), s.ray)) continue;
    ++st.rays_cast;
    for (const octomap::OcTreeKey& k : s.ray) {
      if (!s.grid.contains(k)) continue;  // cannot happen for rays within max range; cheap to be sure
      std::uint8_t& cell = s.grid[s.grid.index(k)];
      cell = static_cast<std::uint8_t>(cell | c.mask);
    }
  }
  st.raycast_ms = ms_since(t_rays);

  // 3. Trees.
  const auto t_trees = std::chrono::steady_clock::now();
  std::array<detail::BatchUpdater, kHypothesisCount> up{detail::BatchUpdater(*trees_[0]),
                                                        detail::BatchUpdater(*trees_[1]),
                                                        detail::BatchUpdater(*trees_[2])};
  const float hit_log = t0.getProbHitLog(), miss_log = t0.getProbMissLog();
  s.grid.sweep([&](const octomap::OcTreeKey& k, std::uint8_t v) {
    for (int h = 0; h < kHypothesisCount; ++h) {
      const auto hs = static_cast<std::size_t>(h);
      if (v & hit_bit(h)) {
        up[hs].update(k, hit_log);
        ++st.hit_voxels[hs];
      } else if (v & end_bit(h)) {
        up[hs].update(k, miss_log);
        ++st.free_voxels[hs];
      }
    }
  });
  for (auto& u : up) u.finish();
  st.tree_update_ms = ms_since(t_trees);
  st.total_ms = ms_since(t_start);
  return st;
}

void MultiHypothesisMap::crop_to_window(const Eigen::Vector3d& center_w_m) {
  if (!center_w_m.allFinite()) {
    throw std::invalid_argument("MultiHypothesisMap::crop_to_window: the window centre is not finite");
  }
  const Eigen::Vector3d half(options_.window_half_xy_m, options_.window_half_xy_m, options_.window_half_z_m);
  for (auto& t : trees_) detail::crop_tree(*t, detail::key_box(*t, center_w_m, half));
}

const octomap::OcTree& MultiHypothesisMap::tree(Hypothesis h) const { return *trees_[static_cast<std::size_t>(h)]; }

std::vector<Eigen::Vector3f> MultiHypothesisMap::occupied_centers(Hypothesis h, const Eigen::Vector3d& center_w_m,
                                                                  double half_xy_m, double half_z_m) const {
  std::vector<Eigen::Vector3f> out;
  if (!center_w_m.allFinite() || !(half_xy_m >= 0.0) || !(half_z_m >= 0.0)) return out;
  const octomap::OcTree& t = tree(h);
  detail::collect_occupied(t, detail::key_box(t, center_w_m, Eigen::Vector3d(half_xy_m, half_xy_m, half_z_m)), out);
  return out;
}

std::vector<std::uint8_t> MultiHypothesisMap::to_binary(Hypothesis h) const {
  std::ostringstream os(std::ios::binary);
  tree(h).writeBinaryData(os);
  const std::string bytes = os.str();
  return {bytes.begin(), bytes.end()};
}

void MultiHypothesisMap::save_bt(const std::string& dir) const {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw std::runtime_error("MultiHypothesisMap::save_bt: '" + dir + "' is not a directory");
  for (Hypothesis h : kAllHypotheses) {
    const std::string stem = hypothesis_name(h);
    const fs::path final_path = fs::path(dir) / (stem + ".bt");
    // octovis or a restarted mapper never opens half a map: a temporary beside it, then a rename.
    files::AtomicFileWriter file(final_path);
    if (!tree(h).writeBinaryConst(file.tmp_path().string())) {
      throw std::runtime_error("MultiHypothesisMap::save_bt: cannot write " + final_path.string());
    }
    try {
      file.commit();
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string("MultiHypothesisMap::save_bt: ") + e.what());
    }
  }
}

std::size_t MultiHypothesisMap::leaf_count(Hypothesis h) const { return tree(h).getNumLeafNodes(); }

std::size_t MultiHypothesisMap::memory_bytes() const {
  std::size_t n = scratch_->grid.bytes();
  for (const auto& t : trees_) n += t->memoryUsage();
  return n;
}

void MultiHypothesisMap::clear() {
  for (auto& t : trees_) t->clear();
}

}  // namespace mav::mapper
