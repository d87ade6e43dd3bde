#include "mav_controller/flight_log.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "mav_files/atomic_file.hpp"

namespace mav::controller {

namespace {

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream s(line);
  while (std::getline(s, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}

}  // namespace

const std::string& flight_log_header() {
  static const std::string h = "t_ns,x_m,y_m,vx_mps,vy_mps,yaw_rad,roll_w_rad,pitch_w_rad,yaw_rate_radps";
  return h;
}

FlightLogError::FlightLogError(const std::string& source, long line, const std::string& why)
    : std::runtime_error(source + ":" + std::to_string(line) + ": " + why), line_(line) {}

namespace {

void write_row(std::ostream& out, const FlightSample& s) {
  out << s.t_ns;
  for (int i = 0; i < kStateDim; ++i) out << "," << s.x(i);
  for (int i = 0; i < kInputDim; ++i) out << "," << s.u(i);
  out << "\n";
}

}  // namespace

void write_flight_log_csv(std::ostream& out, const std::vector<FlightSample>& samples) {
  out << flight_log_header() << "\n" << std::setprecision(17);
  for (const auto& s : samples) write_row(out, s);
  if (!out) throw std::runtime_error("controller: flight log write failed");
}

FlightLogWriter::FlightLogWriter(const std::string& path, int flush_every)
    : path_(path), out_(std::make_unique<std::ofstream>(path)), flush_every_(flush_every < 1 ? 1 : flush_every) {
  if (!*out_) throw std::runtime_error("controller: cannot write flight log '" + path + "'");
  *out_ << flight_log_header() << "\n" << std::setprecision(17);
}

FlightLogWriter::~FlightLogWriter() { flush(); }

void FlightLogWriter::flush() {
  if (!out_ || failed_) return;
  out_->flush();
  failed_ = !*out_;
}

bool FlightLogWriter::append(const FlightSample& sample) {
  if (failed_) return false;
  write_row(*out_, sample);
  if (++rows_ % static_cast<std::size_t>(flush_every_) == 0) out_->flush();
  failed_ = !*out_;
  return !failed_;
}

void write_flight_log_csv(const std::string& path, const std::vector<FlightSample>& samples) {
  std::ostringstream text;
  write_flight_log_csv(text, samples);
  try {
    files::write_file_atomically(path, text.str());  // sysid never reads half a log
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("controller: cannot write flight log ") + e.what());
  }
}

std::vector<FlightSample> read_flight_log_csv(std::istream& in, const std::string& source_name) {
  std::vector<FlightSample> out;
  std::string line;
  long line_no = 0;
  if (!std::getline(in, line)) throw FlightLogError(source_name, 1, "empty file, expected the header");
  ++line_no;
  if (trim(line) != flight_log_header())
    throw FlightLogError(source_name, line_no, "expected the header '" + flight_log_header() + "'");
  constexpr std::size_t kFields = 1 + kStateDim + kInputDim;
  while (std::getline(in, line)) {
    ++line_no;
    line = trim(line);
    if (line.empty()) continue;
    const auto fields = split_commas(line);
    if (fields.size() != kFields)
      throw FlightLogError(source_name, line_no,
                           "expected " + std::to_string(kFields) + " fields, got " + std::to_string(fields.size()));
    FlightSample s;
    {
      const std::string f = trim(fields[0]);
      const auto r = std::from_chars(f.data(), f.data() + f.size(), s.t_ns);
      if (r.ec != std::errc() || r.ptr != f.data() + f.size())
        throw FlightLogError(source_name, line_no, "t_ns: expected an integer, got '" + f + "'");
    }
    for (std::size_t i = 1; i < kFields; ++i) {
      const std::string f = trim(fields[i]);
      double d = 0.0;
      const auto r = std::from_chars(f.data(), f.data() + f.size(), d);
      if (r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(d))
        throw FlightLogError(source_name, line_no, "field " + std::to_string(i + 1) + ": expected a finite number, got '" + f + "'");
      if (i <= static_cast<std::size_t>(kStateDim)) s.x(static_cast<int>(i) - 1) = d;
      else s.u(static_cast<int>(i) - 1 - kStateDim) = d;
    }
    if (!out.empty() && s.t_ns <= out.back().t_ns)
      throw FlightLogError(source_name, line_no, "t_ns must strictly increase (" + std::to_string(s.t_ns) +
                                                    " after " + std::to_string(out.back().t_ns) + ")");
    out.push_back(s);
  }
  return out;
}

std::vector<FlightSample> read_flight_log_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw FlightLogError(path, 0, "cannot open");
  return read_flight_log_csv(f, path);
}

}  // namespace mav::controller
