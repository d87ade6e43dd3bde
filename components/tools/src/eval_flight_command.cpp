// `mav eval flight --campaign FILE`: the seed's Fig. 9 as a campaign of whole-system flights
// (mission_flight.cpp), one cell per density x mode, several seeds per cell; writes a bar chart
// with error bars, a table, an index page linking every flight's report, and campaign.json.
// --resume keeps the flights already finished in the output folder (a campaign runs for hours).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "campaign.hpp"
#include "eval_command.hpp"
#include "flight_report.hpp"
#include "mav_evaluation/charts.hpp"
#include "mav_files/atomic_file.hpp"
#include "mav_runtime/paths.hpp"
#include "mission_flight.hpp"
#include "mission_spec.hpp"

namespace mav::tools {

namespace {

struct EvalFlightFlags {
  std::string campaign;
  std::string out = "eval_flight";
  bool resume = false;
  std::vector<std::string> only;  ///< "high/multi" cells; empty: all
  bool json = false;
};

/// The mission ended as planned: its figures count. A component that did not stop cleanly after
/// the end (Fast DDS 2.9 can abort in a discovery timer during shutdown) is reported, not a
/// reason to fly the cell again.
bool finished_flight(const nlohmann::json& s) {
  const std::string end = s.value("end", "");
  return end == "distance reached" || end == "time limit reached";
}

std::optional<nlohmann::json> load_summary(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;  // half-written by a killed run: fly it again
  }
}

std::string cell_name(const std::string& density, const std::string& mode) { return density + "/" + mode; }

void write_chart(const std::string& path, const CampaignSpec& spec, const std::vector<CampaignCell>& cells) {
  evaluation::BarChart chart;
  chart.title = "autonomous distance per intervention (Fig. 9); error bars: 1 standard error";
  chart.y_label = "m per intervention";
  for (const auto& d : spec.densities) chart.categories.push_back(d.name + " density");
  for (const std::string& mode : spec.modes) {
    evaluation::BarSeries s{mode, {}, cv::Scalar(-1, -1, -1), {}};
    for (const auto& d : spec.densities) {
      double v = NAN, e = 0.0;
      bool lower_bound = false;
      for (const CampaignCell& c : cells) {
        if (c.density == d.name && c.mode == mode) {
          v = c.distance_per_intervention_m, e = c.standard_error_m, lower_bound = c.lower_bound;
        }
      }
      s.values.push_back(v);
      s.errors.push_back(e);
      s.lower_bounds.push_back(lower_bound);
    }
    chart.series.push_back(s);
  }
  chart.references = {{580.0, "paper: 580 m (multi, high density)"}, {1000.0, "target: 1000 m"}};
  evaluation::write_png(path, evaluation::draw_bar_chart(chart, cv::Size(1000, 560)));
}

nlohmann::ordered_json cell_json(const CampaignCell& c, const std::vector<std::string>& flight_dirs) {
  return {{"density", c.density},
          {"mode", c.mode},
          {"flights", c.flights},
          {"autonomous_distance_m", c.autonomous_m},
          {"interventions", c.interventions},
          {"contacts", c.contacts},
          {"distance_per_intervention_m", c.distance_per_intervention_m},
          {"distance_per_intervention_is_lower_bound", c.lower_bound},
          {"standard_error_m", c.standard_error_m},
          {"mean_speed_mps", c.mean_speed_mps},
          {"short_of_minimum_distance", c.short_of_minimum},
          {"flight_dirs", flight_dirs}};
}

std::string cell_row(const CampaignCell& c) {
  char row[256];
  std::snprintf(row, sizeof row, "| %s | %s | %zu | %.0f | %zu | %s%.0f | %.0f | %zu | %.2f |%s", c.density.c_str(),
                c.mode.c_str(), c.flights, c.autonomous_m, c.interventions, c.lower_bound ? ">= " : "",
                c.distance_per_intervention_m, c.standard_error_m, c.contacts, c.mean_speed_mps,
                c.short_of_minimum ? " short of the minimum distance" : "");
  return row;
}

void write_index(const std::string& out, const CampaignSpec& spec, const std::vector<CampaignCell>& cells,
                 const std::vector<std::vector<std::string>>& dirs) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Fig. 9 campaign</title><style>body{font-family:"
       "sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 9px}</style>"
       "</head><body>\n<h1>Fig. 9 campaign: "
    << html_escape(spec.file) << "</h1>\n<img src=\"fig9.png\" alt=\"distance per intervention\">\n"
    << "<table><tr><th>density</th><th>mode</th><th>flights</th><th>autonomous m</th><th>interventions</th>"
       "<th>m per intervention</th><th>&plusmn; m</th><th>contacts</th><th>speed m/s</th><th>reports</th></tr>\n";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const CampaignCell& c = cells[i];
    h << "<tr><td>" << html_escape(c.density) << "</td><td>" << html_escape(c.mode) << "</td><td>" << c.flights
      << "</td><td>" << static_cast<long>(c.autonomous_m) << "</td><td>" << c.interventions << "</td><td>"
      << (c.lower_bound ? "&ge; " : "") << static_cast<long>(c.distance_per_intervention_m) << "</td><td>"
      << static_cast<long>(c.standard_error_m) << "</td><td>" << c.contacts << "</td><td>" << c.mean_speed_mps
      << "</td><td>";
    for (const std::string& d : dirs[i]) {
      const std::string rel = std::filesystem::relative(d, out).string();
      h << "<a href=\"" << html_escape(rel) << "/report.html\">" << html_escape(std::filesystem::path(d).filename().string())
        << "</a> ";
    }
    h << "</td></tr>\n";
  }
  h << "</table></body></html>\n";
  files::write_file_atomically(out + "/index.html", h.str());
}

int run_eval_flight(const EvalFlightFlags& f) {
  const CampaignSpec spec = CampaignSpec::load(f.campaign, runtime::source_dir());
  // Every mission at the campaign's speed before the first flight, not hours into the campaign.
  if (spec.speed_mps) {
    for (const auto& d : spec.densities) {
      MissionSpec::load(d.mission, runtime::source_dir()).override_speed(*spec.speed_mps, spec.file, "speed_mps");
    }
  }
  std::filesystem::create_directories(f.out);
  std::vector<std::pair<std::string, std::string>> cells_to_fly;
  for (const auto& d : spec.densities) {
    for (const std::string& mode : spec.modes) {
      const std::string name = cell_name(d.name, mode);
      if (f.only.empty() || std::find(f.only.begin(), f.only.end(), name) != f.only.end())
        cells_to_fly.emplace_back(d.name, mode);
    }
  }
  for (const std::string& o : f.only) {
    bool known = false;
    for (const auto& [d, m] : cells_to_fly) known = known || cell_name(d, m) == o;
    if (!known) {
      std::cerr << "mav eval flight: --only " << o << ": no such cell in " << spec.file << " (cells are density/mode)\n";
      return 2;
    }
  }
  const std::size_t total = cells_to_fly.size() * spec.seeds.size();
  std::cerr << "campaign " << spec.file << ": " << cells_to_fly.size() << " cells x " << spec.seeds.size()
            << " seeds, " << spec.distance_per_flight_m << " m per flight, into " << f.out << "\n";
  std::vector<CampaignCell> cells;
  std::vector<std::vector<std::string>> cell_dirs;
  std::size_t done = 0;
  bool stopped = false;
  for (const auto& [density, mode] : cells_to_fly) {
    const CampaignDensity& d = *std::find_if(spec.densities.begin(), spec.densities.end(),
                                             [&](const CampaignDensity& x) { return x.name == density; });
    std::vector<nlohmann::json> flights;
    std::vector<std::string> dirs;
    for (const int seed : spec.seeds) {
      ++done;
      const std::string dir = f.out + "/" + density + "-" + mode + "/seed" + std::to_string(seed);
      std::optional<nlohmann::json> summary;
      if (f.resume) {
        summary = load_summary(dir + "/summary.json");
        if (summary && !finished_flight(*summary)) summary.reset();
        if (summary) std::cerr << "[" << done << "/" << total << "] " << cell_name(density, mode) << " seed " << seed
                               << ": kept from an earlier run\n";
      }
      if (!summary && !stopped) {
        std::cerr << "[" << done << "/" << total << "] " << cell_name(density, mode) << " seed " << seed << "\n";
        MissionFlightRequest r;
        r.mission = d.mission;
        r.seed = seed;
        r.mode = mode;
        r.speed_mps = spec.speed_mps;
        r.speed_source = spec.file;
        r.speed_key = "speed_mps";
        r.distance_m = spec.distance_per_flight_m;
        r.lockstep = spec.lockstep;
        r.out = dir;
        // A domain of its own per flight: nothing of the previous flight (a participant still
        // within its lease) is discovered by the next.
        r.domain = 1 + static_cast<int>((static_cast<std::size_t>(::getpid()) + done) % 229);
        const MissionFlightOutcome o = fly_mission(r);
        if (o.exit_code != 0 && finished_flight(o.summary)) {
          std::cerr << "mav eval flight: the flight in " << dir << " ended as planned but a component did not stop "
                       "cleanly (see its flight.log); its figures count\n";
        }
        if (!finished_flight(o.summary)) {
          std::cerr << "mav eval flight: the flight in " << dir << " did not finish (" << o.summary.value("end", "")
                    << "); stopping the campaign: rerun with --resume to go on\n";
          stopped = true;
        } else {
          summary = nlohmann::json(o.summary);
          std::fprintf(stderr, "    %.0f m autonomous, %zu interventions, %zu contacts, %.2f m/s\n",
                       summary->value("autonomous_distance_m", 0.0), summary->value("interventions", std::size_t{0}),
                       summary->value("contacts", std::size_t{0}), summary->value("mean_speed_mps", 0.0));
        }
      }
      if (summary) {
        flights.push_back(*summary);
        dirs.push_back(dir);
      }
    }
    if (!flights.empty()) {
      cells.push_back(pool_cell(density, mode, flights, spec.min_distance_per_cell_m));
      cell_dirs.push_back(dirs);
    }
  }

  nlohmann::ordered_json j{{"campaign", spec.file}, {"complete", !stopped}, {"seeds", spec.seeds},
                           {"distance_per_flight_m", spec.distance_per_flight_m}};
  nlohmann::ordered_json cj = nlohmann::json::array();
  for (std::size_t i = 0; i < cells.size(); ++i) cj.push_back(cell_json(cells[i], cell_dirs[i]));
  j["cells"] = cj;
  // --resume reads campaign.json back: never half of it (temporary beside it, then a rename).
  files::write_file_atomically(f.out + "/campaign.json", j.dump(2) + "\n");
  std::ostringstream table;
  table << "| density | mode | flights | autonomous m | interventions | m per intervention | ± m (1 s.e.) | contacts "
           "| speed m/s |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const CampaignCell& c : cells) table << cell_row(c) << "\n";
  files::write_file_atomically(f.out + "/campaign.md", table.str());
  if (!cells.empty()) {
    write_chart(f.out + "/fig9.png", spec, cells);
    write_index(f.out, spec, cells, cell_dirs);
  }
  if (f.json) {
    std::cout << j.dump(2) << std::endl;
  } else {
    std::cout << table.str() << "chart " << f.out << "/fig9.png, page " << f.out << "/index.html, numbers " << f.out
              << "/campaign.json" << (stopped ? " (incomplete: --resume goes on)" : "") << "\n";
  }
  return stopped ? 1 : 0;
}

}  // namespace

void add_eval_flight_command(CLI::App& eval) {
  auto flags = std::make_shared<EvalFlightFlags>();
  CLI::App* cmd = eval.add_subcommand(
      "flight", "the Fig. 9 campaign: whole-system flights per density x mode x seed, distance per intervention");
  cmd->add_option("--campaign", flags->campaign, "campaign file (config/campaigns/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", flags->out, "output folder")->capture_default_str();
  cmd->add_flag("--resume", flags->resume, "keep the flights already finished in the output folder");
  cmd->add_option("--only", flags->only, "fly only these cells, e.g. high/multi high/single");
  cmd->add_flag("--json", flags->json, "campaign.json on stdout");
  cmd->callback([flags] {
    const int rc = run_eval_flight(*flags);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace mav::tools
