#include "mav_evaluation/pipeline_latency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mav_evaluation/percentiles.hpp"

namespace mav::evaluation {

void SimWallMap::add(std::int64_t sim_t_ns, std::int64_t wall_ns) {
  if (!pairs_.empty() && sim_t_ns <= pairs_.back().first) return;
  pairs_.emplace_back(sim_t_ns, wall_ns);
  if (!first_) first_ = pairs_.front();
  while (pairs_.size() > 2 && pairs_.front().first < sim_t_ns - history_ns_) pairs_.pop_front();
}

std::optional<std::int64_t> SimWallMap::wall_at(std::int64_t sim_t_ns, double max_ahead_s) const {
  if (pairs_.empty() || sim_t_ns < pairs_.front().first) return std::nullopt;
  // The newest pair at or before the stamp.
  auto it = std::upper_bound(pairs_.begin(), pairs_.end(), sim_t_ns,
                             [](std::int64_t t, const auto& p) { return t < p.first; });
  --it;
  const std::int64_t ahead_ns = sim_t_ns - it->first;
  if (it + 1 == pairs_.end() && ahead_ns > static_cast<std::int64_t>(max_ahead_s * 1e9)) return std::nullopt;
  return it->second + ahead_ns;
}

double SimWallMap::realtime_factor() const {
  if (!first_ || pairs_.empty() || pairs_.back().second == first_->second) return 0.0;
  return static_cast<double>(pairs_.back().first - first_->first) /
         static_cast<double>(pairs_.back().second - first_->second);
}

const char* to_string(PipelineStage stage) {
  switch (stage) {
    case PipelineStage::kCamera: return "camera";
    case PipelineStage::kVo: return "vo";
    case PipelineStage::kDepth: return "depth";
    case PipelineStage::kMap: return "map";
    case PipelineStage::kPlan: return "plan";
    case PipelineStage::kCommand: return "command";
  }
  return "?";
}

void PipelineLatency::on_capture(std::int64_t frame_t_ns, std::int64_t capture_wall_ns) {
  auto it = frames_.find(frame_t_ns);
  if (it == frames_.end()) {
    if (frames_.size() >= kMaxFrames) return;
    it = frames_.emplace(frame_t_ns, Frame{}).first;
  }
  if (it->second.capture_wall_ns == kUnset) it->second.capture_wall_ns = capture_wall_ns;
}

void PipelineLatency::on_stage(PipelineStage stage, std::int64_t frame_t_ns, std::int64_t wall_ns) {
  auto it = frames_.find(frame_t_ns);
  if (it == frames_.end()) {
    if (frames_.size() >= kMaxFrames) return;
    it = frames_.emplace(frame_t_ns, Frame{}).first;
  }
  std::int64_t& slot = it->second.stage_wall_ns[static_cast<int>(stage)];
  if (slot == kUnset) slot = wall_ns;
}

PipelineFigures PipelineLatency::figures(double settle_s) const {
  PipelineFigures out;
  std::int64_t first_capture = std::numeric_limits<std::int64_t>::max(), last_capture = 0;
  for (const auto& [t, f] : frames_) {
    if (f.capture_wall_ns == kUnset) continue;
    first_capture = std::min(first_capture, f.capture_wall_ns);
    last_capture = std::max(last_capture, f.capture_wall_ns);
    ++out.camera_frames;
  }
  if (out.camera_frames == 0) return out;
  out.wall_span_s = 1e-9 * static_cast<double>(last_capture - first_capture);
  const std::int64_t settled_before = last_capture - static_cast<std::int64_t>(settle_s * 1e9);
  std::size_t settled_frames = 0;
  for (const auto& [t, f] : frames_) settled_frames += f.capture_wall_ns != kUnset && f.capture_wall_ns <= settled_before;

  for (int s = 0; s < kPipelineStages; ++s) {
    StageFigures st;
    st.name = to_string(static_cast<PipelineStage>(s));
    std::vector<double> total_ms, step_ms;
    std::size_t settled_reached = 0;
    for (const auto& [t, f] : frames_) {
      if (f.capture_wall_ns == kUnset || f.stage_wall_ns[s] == kUnset) continue;
      ++st.frames;
      if (f.capture_wall_ns <= settled_before) ++settled_reached;
      total_ms.push_back(1e-6 * static_cast<double>(f.stage_wall_ns[s] - f.capture_wall_ns));
      for (int p = s - 1; p >= 0; --p) {  // the nearest earlier stage this frame reached
        if (f.stage_wall_ns[p] == kUnset) continue;
        step_ms.push_back(1e-6 * static_cast<double>(f.stage_wall_ns[s] - f.stage_wall_ns[p]));
        break;
      }
    }
    st.reached_fraction = settled_frames ? static_cast<double>(settled_reached) / static_cast<double>(settled_frames) : 0.0;
    st.rate_hz = out.wall_span_s > 0 ? static_cast<double>(st.frames) / out.wall_span_s : 0.0;
    st.p50_ms = percentile(total_ms, 0.5);
    st.p95_ms = percentile(total_ms, 0.95);
    st.p99_ms = percentile(total_ms, 0.99);
    st.max_ms = total_ms.empty() ? std::numeric_limits<double>::quiet_NaN()
                                 : *std::max_element(total_ms.begin(), total_ms.end());
    st.step_p50_ms = percentile(step_ms, 0.5);
    st.step_p95_ms = percentile(step_ms, 0.95);
    out.stages.push_back(st);
  }
  out.vo_dropped_fraction = 1.0 - out.stages[static_cast<int>(PipelineStage::kVo)].reached_fraction;
  return out;
}

}  // namespace mav::evaluation
