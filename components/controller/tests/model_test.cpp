// The model file and the flight log: exact round trips, refusal of wrong dimensions, non-finite
// numbers, bad headers and out-of-order stamps; the tilt rotation and the point-mass model.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "mav_controller/flight_log.hpp"
#include "mav_controller/linear_model.hpp"

using namespace mav::controller;
namespace config = mav::config;

namespace {

LinearModel sample_model() {
  StateVector sigma;
  sigma << 0.001, 0.002, 0.03, 0.04, 0.005;
  LinearModel m = point_mass_model(0.05, 0.3, 9.81, sigma);
  m.A(2, 4) = 1.0 / 3.0;
  m.calm_error.mean << 1e-4, -2e-4, 3e-3, -4e-3, 0.0;
  return m;
}

std::string replace_line(const std::string& yaml, const std::string& key, const std::string& line) {
  std::istringstream in(yaml);
  std::ostringstream out;
  for (std::string l; std::getline(in, l);) out << (l.rfind(key + ":", 0) == 0 ? line : l) << "\n";
  return out.str();
}

}  // namespace

TEST(LinearModel, YamlRoundTripIsExact) {
  const LinearModel m = sample_model();
  const LinearModel r = LinearModel::from_config(config::Node::from_string(m.to_yaml("test"), "model.yaml"));
  EXPECT_EQ(r.A, m.A);
  EXPECT_EQ(r.B, m.B);
  EXPECT_EQ(r.dt_s, m.dt_s);
  EXPECT_EQ(r.calm_error.mean, m.calm_error.mean);
  EXPECT_EQ(r.calm_error.variance, m.calm_error.variance);
  EXPECT_EQ(r.calm_error.samples, m.calm_error.samples);
}

TEST(LinearModel, RefusesWrongDimensions) {
  const std::string good = sample_model().to_yaml();
  const std::string bad = replace_line(good, "A", "A: [1, 2, 3]");
  try {
    LinearModel::from_config(config::Node::from_string(bad, "model.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.file(), "model.yaml");
    EXPECT_EQ(e.key(), "A");
    EXPECT_NE(std::string(e.what()).find("25"), std::string::npos) << e.what();
  }
  const std::string bad_b = replace_line(good, "B", "B: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]");
  EXPECT_THROW(LinearModel::from_config(config::Node::from_string(bad_b, "m")), config::ConfigError);
  const std::string no_b = replace_line(good, "B", "");
  EXPECT_THROW(LinearModel::from_config(config::Node::from_string(no_b, "m")), config::ConfigError);
}

TEST(LinearModel, RefusesNonFiniteAndUnknownKeys) {
  const std::string good = sample_model().to_yaml();
  std::string inf = replace_line(good, "dt_s", "dt_s: 0.05\nunknown_key: 1");
  EXPECT_THROW(LinearModel::from_config(config::Node::from_string(inf, "m")), config::ConfigError);
  std::string a = "A: [.inf";
  for (int i = 1; i < 25; ++i) a += ", 0";
  a += "]";
  try {
    LinearModel::from_config(config::Node::from_string(replace_line(good, "A", a), "m.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("A[0]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LinearModel::from_config(config::Node::from_string(replace_line(good, "dt_s", "dt_s: -1"), "m")),
               config::ConfigError);
}

TEST(FlightLog, RoundTripIsExact) {
  std::vector<FlightSample> v(3);
  for (int i = 0; i < 3; ++i) {
    v[i].t_ns = 50'000'000LL * i + 7;
    v[i].x << 1.0 / 3 + i, -2.5, 0.1, std::numbers::pi, -1e-9;
    v[i].u << 0.01 * i, -0.02, 0.3;
  }
  std::stringstream s;
  write_flight_log_csv(s, v);
  const auto r = read_flight_log_csv(s, "log.csv");
  ASSERT_EQ(r.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r[i].t_ns, v[i].t_ns);
    EXPECT_EQ(r[i].x, v[i].x);
    EXPECT_EQ(r[i].u, v[i].u);
  }
}

TEST(FlightLog, StreamingWriterMatchesTheBatchWriter) {
  const std::string path = ::testing::TempDir() + "/streamed_flight_log.csv";
  std::vector<FlightSample> v(25);
  for (int i = 0; i < 25; ++i) {
    v[i].t_ns = 50'000'000LL * i;
    v[i].x << 0.1 * i, 1.0 / 7, -0.5, 2.0, 0.25;
    v[i].u << -0.01 * i, 0.02, 0.0;
  }
  {
    FlightLogWriter writer(path, 10);
    for (const auto& s : v) EXPECT_TRUE(writer.append(s));
    EXPECT_EQ(writer.rows(), 25u);
  }
  const auto r = read_flight_log_csv(path);
  ASSERT_EQ(r.size(), 25u);
  EXPECT_EQ(r[24].x, v[24].x);
  EXPECT_EQ(r[3].u, v[3].u);
  EXPECT_THROW(FlightLogWriter("/nonexistent/dir/log.csv"), std::runtime_error);
}

TEST(FlightLog, RefusesBadRows) {
  const std::string h = flight_log_header() + "\n";
  auto read = [](const std::string& text) {
    std::istringstream in(text);
    return read_flight_log_csv(in, "log.csv");
  };
  EXPECT_THROW(read("t,x\n"), FlightLogError);
  EXPECT_THROW(read(h + "0,1,2,3,4,5,6,7\n"), FlightLogError);            // 8 fields
  EXPECT_THROW(read(h + "0,1,2,3,nan,5,6,7,8\n"), FlightLogError);        // NaN
  EXPECT_THROW(read(h + "0,1,2,3,4x,5,6,7,8\n"), FlightLogError);         // junk
  try {
    read(h + "10,1,2,3,4,5,6,7,8\n5,1,2,3,4,5,6,7,8\n");
    FAIL();
  } catch (const FlightLogError& e) {
    EXPECT_EQ(e.line(), 3);
  }
  EXPECT_EQ(read(h + "10,1,2,3,4,5,6,7,8\n\n20,1,2,3,4,5,6,7,8\n").size(), 2u);
}

TEST(Tilt, WorldToBodyRotation) {
  // At yaw 90 deg the body's right side (-y body) faces world +x: a forward (world +x) tilt is a
  // positive body roll.
  const Eigen::Vector2d b = body_tilt_from_world(0.0, 0.1, std::numbers::pi / 2);
  EXPECT_NEAR(b(0), 0.1, 1e-15);
  EXPECT_NEAR(b(1), 0.0, 1e-15);
  const Eigen::Vector2d b0 = body_tilt_from_world(0.2, -0.1, 0.0);
  EXPECT_DOUBLE_EQ(b0(0), 0.2);
  EXPECT_DOUBLE_EQ(b0(1), -0.1);
  const Eigen::Vector2d w = world_tilt_from_body(b(0), b(1), std::numbers::pi / 2);
  EXPECT_NEAR(w(0), 0.0, 1e-15);
  EXPECT_NEAR(w(1), 0.1, 1e-15);
  EXPECT_NEAR(wrap_angle_rad(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(-std::numbers::pi), std::numbers::pi, 1e-12);
}

TEST(LinearModel, PointMassMatchesFineIntegration) {
  const double dt = 0.05, c = 0.3, g = 9.81;
  const LinearModel m = point_mass_model(dt, c, g);
  StateVector x;
  x << 1.0, -2.0, 0.5, -0.3, 0.2;
  InputVector u;
  u << 0.05, 0.1, 0.4;
  // RK-free fine Euler: 1e5 substeps.
  StateVector y = x;
  const int n = 100000;
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const double ax = g * u(kPitchW) - c * y(kVx), ay = -g * u(kRollW) - c * y(kVy);
    y(kX) += h * y(kVx) + 0.5 * h * h * ax;
    y(kY) += h * y(kVy) + 0.5 * h * h * ay;
    y(kVx) += h * ax;
    y(kVy) += h * ay;
    y(kYaw) += h * u(kYawRate);
  }
  EXPECT_LT((m.predict(x, u) - y).norm(), 1e-7);
}

TEST(LinearModel, PositionInvariantFormDropsOnlyThePositionColumns) {
  LinearModel m = sample_model();
  EXPECT_EQ(m.position_coupling(), 0.0);  // the point mass does not care where it is
  m.A(kVx, kX) = -0.0025;
  m.A(kYaw, kY) = 2e-4;
  m.A(kY, kY) = 0.9999;
  EXPECT_DOUBLE_EQ(m.position_coupling(), 0.0025);
  const LinearModel p = m.position_invariant();
  EXPECT_EQ(p.position_coupling(), 0.0);
  EXPECT_EQ(p.A.col(kX), StateVector::Unit(kX));
  EXPECT_EQ(p.A.col(kY), StateVector::Unit(kY));
  EXPECT_EQ(p.A.rightCols<3>(), m.A.rightCols<3>());
  EXPECT_EQ(p.B, m.B);
  EXPECT_EQ(p.dt_s, m.dt_s);
  EXPECT_EQ(p.calm_error.variance, m.calm_error.variance);
  // Its one-step prediction is the same wherever the vehicle is.
  StateVector x;
  x << 3.0, -2.0, 1.5, 0.2, 0.4;
  const InputVector u(0.01, 0.05, 0.1);
  StateVector far = x;
  far.head<2>() += Eigen::Vector2d(200.0, -50.0);
  StateVector d = p.predict(far, u) - p.predict(x, u);
  d.head<2>() -= Eigen::Vector2d(200.0, -50.0);
  EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-12);
}
