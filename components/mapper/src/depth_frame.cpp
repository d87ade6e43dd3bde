#include "mav_mapper/depth_frame.hpp"

#include <cmath>

namespace mav::mapper {

namespace {

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

std::string mat_problem(const char* name, const cv::Mat& m, int w, int h) {
  if (m.empty()) return std::string(name) + " is empty";
  if (m.type() != CV_32FC1) return std::string(name) + " is not CV_32FC1 (type " + std::to_string(m.type()) + ")";
  if (m.cols != w || m.rows != h) {
    return std::string(name) + " is " + size_text(m.cols, m.rows) + ", the frame " + size_text(w, h);
  }
  return "";
}

}  // namespace

std::string check_depth_frame(const DepthFrame& f, int expected_width, int expected_height) {
  if (f.width <= 0 || f.height <= 0) return "frame size " + size_text(f.width, f.height) + " is not positive";
  if ((expected_width > 0 && f.width != expected_width) || (expected_height > 0 && f.height != expected_height)) {
    return "frame size " + size_text(f.width, f.height) + " differs from the camera's " +
           size_text(expected_width, expected_height);
  }
  if (std::string e = mat_problem("inv_depth_per_m", f.inv_depth_per_m, f.width, f.height); !e.empty()) return e;
  if (std::string e = mat_problem("inv_depth_var", f.inv_depth_var, f.width, f.height); !e.empty()) return e;
  if (!std::isfinite(f.fx_px) || !std::isfinite(f.fy_px) || f.fx_px <= 0.0 || f.fy_px <= 0.0) {
    return "focal lengths fx " + std::to_string(f.fx_px) + ", fy " + std::to_string(f.fy_px) +
           " px are not finite and positive";
  }
  if (!std::isfinite(f.cx_px) || !std::isfinite(f.cy_px) || f.cx_px < 0.0 || f.cy_px < 0.0) {
    return "principal point cx " + std::to_string(f.cx_px) + ", cy " + std::to_string(f.cy_px) +
           " px is not finite and non-negative";
  }
  const Eigen::Matrix4d& M = f.T_world_cam.matrix();
  if (!M.allFinite()) return "T_world_cam is not finite";
  const Eigen::Matrix3d R = f.T_world_cam.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() < 0.0) {
    return "T_world_cam's rotation is not a rotation (orthonormality error " +
           std::to_string((R.transpose() * R - Eigen::Matrix3d::Identity()).norm()) + ")";
  }
  return "";
}

}  // namespace mav::mapper
