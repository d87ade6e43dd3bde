// `mav eval faults`: issue 9's fault campaign as one command. Flies a realtime mission with every
// host on this machine and, in turn, SIGKILLs each vehicle and base-station process, SIGSTOPs one
// for 2 s and SIGKILLs the whole base-station host, letting the launcher restart them by the
// deploy file's policy. Per fault: rejoin and resume times, the speed while down (the failsafe
// brakes and hovers), contacts and interventions (mav_evaluation/fault_outcome.hpp); from the
// flight's recording, the gap each fault left in the faulted processes' output streams and
// whether every message of those streams still decodes (a gap, not corrupted data). Writes
// faults.json, faults.md, faults.png and the flight's own report.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "config_path.hpp"
#include "eval_command.hpp"
#include "mav_evaluation/charts.hpp"
#include "mav_files/atomic_file.hpp"
#include "mav_evaluation/fault_plan.hpp"
#include "mav_introspection/cdr_decoder.hpp"
#include "mav_introspection/idl_schema.hpp"
#include "mav_mcap/reader.hpp"
#include "mav_runtime/topics.hpp"
#include "mission_flight.hpp"

namespace mav::tools {

namespace {

struct EvalFaultsFlags {
  std::string mission = "config/missions/high_density.yaml";
  int seed = 201;  // not one of the tuning seeds
  std::string out = "eval_faults";
  double first_at_s = 25.0, spacing_s = 15.0, max_resume_s = 3.0;
  std::vector<std::string> kill{"sensors", "state_estimator", "controller", "direct_vo", "mapper", "planner", "monitor"};
  std::string stall = "direct_vo";
  std::string host = "base_station";
  bool record = true;
  bool json = false;
};

/// The stream that shows a process of the all-in-one deploy file doing its work (the monitor
/// publishes heartbeats only: none).
std::optional<runtime::Stream> output_stream(const std::string& process) {
  static const std::map<std::string, runtime::Stream> streams{
      {"sensors", runtime::Stream::kImu},          {"state_estimator", runtime::Stream::kState},
      {"controller", runtime::Stream::kAttitudeCommand}, {"direct_vo", runtime::Stream::kVoPose},
      {"mapper", runtime::Stream::kObstacleMap},   {"planner", runtime::Stream::kTrajectory}};
  const auto it = streams.find(process);
  if (it == streams.end()) return std::nullopt;
  return it->second;
}

struct TopicLog {
  std::vector<std::uint64_t> log_ns;
  std::size_t undecodable = 0;
  std::string first_problem;
};

/// Log times of every message of `topics` (ROS names, as the recording has them) in the
/// recording, each decoded with its schema.
std::map<std::string, TopicLog> read_topics(const std::string& path, const std::vector<std::string>& topics,
                                            std::vector<std::string>& problems) {
  std::map<std::string, TopicLog> out;
  for (const auto& t : topics) out[t];
  mcap::Reader reader;
  reader.open(path);
  const auto schemas = introspection::SchemaSet::from_embedded();
  const mcap::ReadReport report = reader.read_all([&](const mcap::MessageView& m) {
    const auto it = out.find(m.channel->topic);
    if (it == out.end()) return;
    it->second.log_ns.push_back(m.log_time_ns);
    const auto type = m.channel->metadata.find("dds_type");
    const introspection::StructType* st =
        type == m.channel->metadata.end() ? nullptr : schemas.find_struct(introspection::idl_name_from_dds(type->second));
    try {
      if (!st) throw std::runtime_error("no schema for the channel");
      introspection::decode_sample(m.data, *st);
    } catch (const std::exception& e) {
      if (it->second.undecodable++ == 0) it->second.first_problem = e.what();
    }
  }, mcap::ReadOrder::kLogTime);
  for (const auto& issue : report.issues) problems.push_back(issue.what());
  for (auto& [topic, log] : out) std::sort(log.log_ns.begin(), log.log_ns.end());
  return out;
}

/// The silence the fault left: the longest interval between two consecutive messages from
/// 0.5 s before it to 12 s after (messages already in the recorder's queue when the writer died
/// still arrive after the kill, so the interval around the kill's instant alone can be short).
double gap_s(const TopicLog& log, std::int64_t sent_wall_ns) {
  const auto from = static_cast<std::uint64_t>(sent_wall_ns - 500'000'000);
  const auto to = static_cast<std::uint64_t>(sent_wall_ns + 12'000'000'000);
  auto it = std::lower_bound(log.log_ns.begin(), log.log_ns.end(), from);
  if (it == log.log_ns.end()) return NAN;
  double longest = NAN;
  for (auto next = it + 1; next != log.log_ns.end() && *it <= to; ++it, ++next) {
    const double g = 1e-9 * static_cast<double>(*next - *it);
    if (!(g <= longest)) longest = g;
  }
  return longest;
}

void write_chart(const std::string& path, const nlohmann::ordered_json& faults, double max_resume_s) {
  evaluation::BarChart chart;
  chart.title = "fault campaign: time from each fault to rejoin and to flying on new perception";
  chart.y_label = "seconds after the fault";
  evaluation::BarSeries rejoin{"process back (first heartbeat)", {}}, resume{"flight resumed (command on a new frame)", {}};
  for (const auto& f : faults) {
    chart.categories.push_back(f.value("fault", ""));
    rejoin.values.push_back(f["rejoin_s"].is_number() ? f["rejoin_s"].get<double>() : NAN);
    resume.values.push_back(f["resume_s"].is_number() ? f["resume_s"].get<double>() : NAN);
  }
  chart.series = {rejoin, resume};
  chart.references = {{max_resume_s, "target: resumed within " + std::to_string(static_cast<int>(max_resume_s)) + " s"}};
  evaluation::write_png(path, evaluation::draw_bar_chart(chart, cv::Size(1200, 560)));
}

void write_markdown(const std::string& path, const nlohmann::ordered_json& j) {
  const auto num = [](const nlohmann::json& v, const char* fmt) {
    if (!v.is_number()) return std::string("—");
    char buf[32];
    std::snprintf(buf, sizeof buf, fmt, v.get<double>());
    return std::string(buf);
  };
  std::ostringstream md;
  md << "| fault | at s | rejoin s | resume s | speed at fault m/s | max speed while down m/s | contacts + "
        "interventions | output gap s | undecodable | pass |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& f : j["faults"]) {
    md << "| " << f.value("fault", "") << " | " << num(f["t_s"], "%.1f") << " | " << num(f["rejoin_s"], "%.2f")
       << " | " << num(f["resume_s"], "%.2f") << " | " << num(f["speed_at_fault_mps"], "%.2f") << " | "
       << num(f["max_speed_while_down_mps"], "%.2f") << " | "
       << f.value("contacts", std::size_t{0}) + f.value("interventions", std::size_t{0}) << " | "
       << (f.contains("output_gap_s") ? num(f["output_gap_s"], "%.2f") : "—") << " | "
       << (f.contains("undecodable") ? std::to_string(f["undecodable"].get<std::size_t>()) : "—") << " | "
       << (f.value("passed", false) ? "yes" : "**no**") << " |\n";
  }
  files::write_file_atomically(path, md.str());
}

int run_eval_faults(const EvalFaultsFlags& flags) {
  std::vector<evaluation::FaultSpec> plan =
      evaluation::fault_campaign_schedule(flags.kill, flags.stall, flags.host, flags.first_at_s, flags.spacing_s);
  MissionFlightRequest req;
  req.mission = resolve_config_path(flags.mission);
  req.seed = flags.seed;
  req.out = flags.out;
  req.faults = plan;
  req.end_after_faults = true;
  req.distance_m = 1e5;  // the schedule ends the flight, not the distance
  req.record = flags.record;
  req.max_resume_s = flags.max_resume_s;
  std::filesystem::create_directories(flags.out);
  std::cerr << "fault campaign: " << plan.size() << " faults, the first at " << flags.first_at_s << " s, one every "
            << flags.spacing_s << " s of simulated time:";
  for (const auto& f : plan) std::cerr << " " << f.to_string();
  std::cerr << "\n";
  MissionFlightOutcome o = fly_mission(req);
  nlohmann::ordered_json& j = o.summary;
  if (!j.contains("faults")) j["faults"] = nlohmann::json::array();

  std::vector<std::string> problems;
  if (flags.record && std::filesystem::exists(o.out_dir + "/flight.mcap")) {
    const std::string vehicle = "mav1";
    std::vector<std::string> topics;
    for (const std::string& p : flags.kill) {
      if (const auto s = output_stream(p)) topics.push_back(runtime::ros_topic_name(runtime::topic_name(vehicle, *s)));
    }
    const std::map<std::string, TopicLog> logs = read_topics(o.out_dir + "/flight.mcap", topics, problems);
    for (auto& f : j["faults"]) {
      double worst_gap = NAN;
      std::size_t undecodable = 0;
      for (const auto& p : f["processes"]) {
        const auto s = output_stream(p.get<std::string>());
        if (!s) continue;
        const TopicLog& log = logs.at(runtime::ros_topic_name(runtime::topic_name(vehicle, *s)));
        const double g = gap_s(log, f.value("sent_wall_ns", std::int64_t{0}));
        if (std::isfinite(g)) worst_gap = std::isfinite(worst_gap) ? std::max(worst_gap, g) : g;
        undecodable += log.undecodable;
        if (!log.first_problem.empty()) problems.push_back(log.first_problem);
      }
      f["output_gap_s"] = std::isfinite(worst_gap) ? nlohmann::json(worst_gap) : nlohmann::json(nullptr);
      f["undecodable"] = undecodable;
    }
    nlohmann::ordered_json counts = nlohmann::json::object();
    for (const auto& [topic, log] : logs) counts[topic] = {{"messages", log.log_ns.size()}, {"undecodable", log.undecodable}};
    j["recording_check"] = {{"file", o.out_dir + "/flight.mcap"}, {"topics", counts}, {"problems", problems}};
  }
  bool all_passed = j["faults"].size() == plan.size();
  for (const auto& f : j["faults"]) all_passed = all_passed && f.value("passed", false);
  j["faults_all_passed"] = all_passed;
  files::write_file_atomically(flags.out + "/faults.json", j.dump(2) + "\n");
  write_markdown(flags.out + "/faults.md", j);
  try {
    write_chart(flags.out + "/faults.png", j["faults"], flags.max_resume_s);
  } catch (const std::exception& e) {
    std::cerr << "mav eval faults: no chart: " << e.what() << "\n";
  }
  if (flags.json) {
    std::cout << j.dump(2) << std::endl;
  } else {
    print_flight_summary(j, o.out_dir);
    std::printf("faults: %s/faults.md, faults.png, faults.json; %s\n", flags.out.c_str(),
                all_passed ? "every fault passed" : "NOT every fault passed");
    for (const auto& p : problems) std::printf("recording: %s\n", p.c_str());
  }
  return all_passed && problems.empty() && o.exit_code == 0 ? 0 : 1;
}

}  // namespace

void add_eval_faults_command(CLI::App& eval) {
  auto flags = std::make_shared<EvalFaultsFlags>();
  CLI::App* cmd = eval.add_subcommand(
      "faults", "the fault campaign: kill each component mid-flight, stall one, kill the base station; rejoin, "
                "resume and safety per fault");
  cmd->add_option("--mission", flags->mission, "mission to fly (realtime)")->capture_default_str();
  cmd->add_option("--seed", flags->seed, "forest and wind seed")->capture_default_str();
  cmd->add_option("--out", flags->out, "output folder")->capture_default_str();
  cmd->add_option("--first-at", flags->first_at_s, "simulated seconds before the first fault")
      ->check(CLI::Range(5.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--spacing", flags->spacing_s, "simulated seconds from one fault to the next")
      ->check(CLI::Range(5.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--kill", flags->kill, "processes to SIGKILL, one after the other")->capture_default_str();
  cmd->add_option("--stall", flags->stall, "process to SIGSTOP for 2 s (\"\": none)")->capture_default_str();
  cmd->add_option("--host", flags->host, "host whose processes are all SIGKILLed at once (\"\": none)")
      ->capture_default_str();
  cmd->add_option("--max-resume", flags->max_resume_s, "a fault passes when the flight resumed within this, s")
      ->check(CLI::Range(0.5, 60.0))
      ->capture_default_str();
  cmd->add_flag("!--no-record", flags->record, "no recording (and no check of the output streams' gaps)");
  cmd->add_flag("--json", flags->json, "faults.json on stdout");
  cmd->callback([flags] {
    const int rc = run_eval_faults(*flags);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace mav::tools
