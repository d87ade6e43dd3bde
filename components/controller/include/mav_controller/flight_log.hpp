#pragma once
// The flight log every flight can write: one row per control step with the model state x(t) and
// the command u(t) that was sent at t (the training data of seed Eq. 8).
//
// CSV, header line exactly:
//   t_ns,x_m,y_m,vx_mps,vy_mps,yaw_rad,roll_w_rad,pitch_w_rad,yaw_rate_radps
// t_ns integer nanoseconds, the rest decimal numbers (17 significant digits when written here).
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mav_controller/types.hpp"

namespace mav::controller {

/// One logged control step: x(t) measured, u(t) commanded at t.
struct FlightSample {
  std::int64_t t_ns = 0;
  StateVector x = StateVector::Zero();
  InputVector u = InputVector::Zero();
};

/// The header line (without newline).
const std::string& flight_log_header();

/// Writes the header and one row per sample. Throws std::runtime_error on a write failure. The
/// path form writes a finished file: a temporary beside it, then a rename (mav_files).
void write_flight_log_csv(std::ostream& out, const std::vector<FlightSample>& samples);
void write_flight_log_csv(const std::string& path, const std::vector<FlightSample>& samples);

/// Writes a log row by row during a flight (the controller node): the header on open, one row per
/// append, flushed every `flush_every` rows so a crash loses at most that many.
class FlightLogWriter {
 public:
  /// Throws std::runtime_error naming the path when it cannot be created.
  explicit FlightLogWriter(const std::string& path, int flush_every = 20);
  ~FlightLogWriter();
  FlightLogWriter(const FlightLogWriter&) = delete;
  FlightLogWriter& operator=(const FlightLogWriter&) = delete;
  /// False once a write has failed (the disk is full): the flight goes on, the log stops.
  bool append(const FlightSample& sample);
  /// Writes out every row appended so far (the node's stop(), on SIGTERM/SIGINT); the destructor
  /// does it too.
  void flush();
  std::size_t rows() const { return rows_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<std::ofstream> out_;
  int flush_every_;
  std::size_t rows_ = 0;
  bool failed_ = false;
};

/// A log that could not be read: the file, the 1-based line and why.
class FlightLogError : public std::runtime_error {
 public:
  FlightLogError(const std::string& source, long line, const std::string& why);
  long line() const { return line_; }

 private:
  long line_;
};

/// Reads a log written by write_flight_log_csv: the header must match, every row must have 9
/// fields, numbers must parse completely and be finite, t_ns must strictly increase. Empty
/// lines are skipped. Throws FlightLogError naming the line.
std::vector<FlightSample> read_flight_log_csv(std::istream& in, const std::string& source_name);
std::vector<FlightSample> read_flight_log_csv(const std::string& path);

}  // namespace mav::controller
