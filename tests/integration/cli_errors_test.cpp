// Bad input at start-up: a malformed config, QoS XML or deploy file, or an unknown profile or
// component, ends the process with status 2 and one line naming the file, the key (or line)
// and what was expected.
#include <gtest/gtest.h>

#include <fstream>

#include "process.hpp"

using mav::test::bin_dir;
using mav::test::run_command;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

void expect_one_line_error(const mav::test::RunResult& r, const std::vector<std::string>& fragments) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  for (const auto& f : fragments) EXPECT_NE(lines[0].find(f), std::string::npos) << "missing '" << f << "' in: " << lines[0];
}

}  // namespace

TEST(CliErrors, ConfigValueOutOfRange) {
  const auto cfg = write_file("sensors_bad_rate.yaml", "dataset: /tmp\nplayer:\n  rate: -3\n");
  expect_one_line_error(run_command(bin_dir() + "/mav_sensors --config " + cfg),
                        {cfg, "key 'player.rate'", "[0, 1000]", "-3"});
}

TEST(CliErrors, ConfigUnknownKeyIsATypo) {
  const auto cfg = write_file("sensors_typo.yaml", "datset: /tmp\n");
  expect_one_line_error(run_command(bin_dir() + "/mav_sensors --config " + cfg), {cfg, "key 'datset'", "unknown key"});
}

TEST(CliErrors, ConfigSyntaxError) {
  const auto cfg = write_file("monitor_syntax.yaml", "report_period_s: [1, 2\nstale_after_s: 3\n");
  expect_one_line_error(run_command(bin_dir() + "/mav_monitor --config " + cfg), {cfg, "line", "valid YAML"});
}

TEST(CliErrors, MalformedQosXmlNamesTheLine) {
  const auto xml = write_file("broken_qos.xml", "<?xml version=\"1.0\"?>\n<dds>\n  <profiles>\n    <participant profile_name=\"wired\">\n  </profiles>\n</dds>\n");
  expect_one_line_error(run_command(bin_dir() + "/mav_monitor --qos " + xml), {xml, "line", "well-formed XML"});
}

TEST(CliErrors, AProfileFastDdsRejectsIsReportedWithItsMessageAndTheFile) {
  // Well-formed XML that Fast DDS's own parser refuses (a reliability kind it does not know).
  const auto xml = write_file("rejected_qos.xml",
                              "<?xml version=\"1.0\"?>\n<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
                              "  <profiles>\n    <data_writer profile_name=\"video\"><qos><reliability><kind>SOMETIMES</kind>"
                              "</reliability></qos></data_writer>\n  </profiles>\n</dds>\n");
  expect_one_line_error(run_command(bin_dir() + "/mav_monitor --qos " + xml),
                        {xml, "a valid Fast DDS profiles document", "kind"});
}

TEST(CliErrors, UnknownParticipantProfile) {
  expect_one_line_error(run_command(bin_dir() + "/mav_monitor --participant-profile carrier_pigeon"),
                        {"profiles.xml", "participant profile_name", "wired", "'carrier_pigeon'"});
}

TEST(CliErrors, ControllerRefusesAModelWithWrongDimensions) {
  const auto model = write_file("model_bad.yaml", "dt_s: 0.05\nA: [1, 0, 0, 1]\nB: [0, 0, 0]\n");
  const auto cfg = write_file("controller_bad_model.yaml", "model: " + model + "\n");
  expect_one_line_error(run_command(bin_dir() + "/mav_controller --config " + cfg), {model, "A"});
}

TEST(CliErrors, ControllerRefusesAnUnstableClosedLoop) {
  // x(t+1) = 2 x(t) with no input reaching x: nothing can stabilise it.
  std::string a = "A: [2";
  for (int i = 1; i < 25; ++i) a += i % 6 == 0 ? ", 1" : ", 0";
  std::string b = "B: [0, 0, 0";
  for (int i = 3; i < 15; ++i) b += i % 4 == 0 ? ", 0.01" : ", 0";
  const auto model = write_file("model_unstable.yaml", "dt_s: 0.05\n" + a + "]\n" + b +
                                                           "]\ncalm_error: {mean: [0, 0, 0, 0, 0], variance: [1e-6, 1e-6, "
                                                           "1e-4, 1e-4, 1e-4], samples: 100}\n");
  const auto cfg = write_file("controller_unstable.yaml", "model: " + model + "\n");
  expect_one_line_error(run_command(bin_dir() + "/mav_controller --config " + cfg), {model});
}

TEST(CliErrors, MissingDatasetNamesTheFile) {
  expect_one_line_error(run_command(bin_dir() + "/mav_sensors --dataset /nonexistent/euroc"), {"/nonexistent/euroc"});
}

TEST(CliErrors, DeployFileBadPolicy) {
  const auto deploy = write_file("bad_deploy.yaml",
                                 "hosts:\n  vehicle:\n    components:\n      - component: monitor\n"
                                 "        config: config/monitor/base_station.yaml\n        restart: sometimes\n");
  expect_one_line_error(run_command(bin_dir() + "/mav launch " + deploy + " --dry-run"),
                        {deploy, "restart", "never|on-failure|always", "sometimes"});
}

TEST(CliErrors, DeployFileUnknownComponent) {
  const auto deploy = write_file("unknown_component.yaml",
                                 "hosts:\n  vehicle:\n    components:\n      - component: teleporter\n"
                                 "        config: config/monitor/base_station.yaml\n");
  expect_one_line_error(run_command(bin_dir() + "/mav launch " + deploy + " --dry-run"),
                        {deploy, "teleporter", "monitor", "sensors"});
}

TEST(CliErrors, PlannerRefusesAnEmptyOrCorruptLibrary) {
  const auto empty = write_file("library_empty.txt", "");
  const auto cfg_empty = write_file("planner_empty_library.yaml", "library: " + empty + "\n");
  expect_one_line_error(run_command(bin_dir() + "/mav_planner --config " + cfg_empty), {empty, "library"});
  // A real library with one sample altered: the checksum no longer matches.
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  std::string text = mav::test::slurp(src + "/config/planner/library.txt");
  const std::size_t at = text.find("\nsample 0.25 ");
  ASSERT_NE(at, std::string::npos);
  text[at + 13] = text[at + 13] == '1' ? '2' : '1';
  const auto corrupt = write_file("library_corrupt.txt", text);
  const auto cfg_corrupt = write_file("planner_corrupt_library.yaml", "library: " + corrupt + "\n");
  expect_one_line_error(run_command(bin_dir() + "/mav_planner --config " + cfg_corrupt), {corrupt, "checksum"});
}

TEST(CliErrors, MapperRefusesAnOutOfRangeResolution) {
  const auto cfg = write_file("mapper_bad.yaml", "mapper:\n  resolution_m: -1\n");
  expect_one_line_error(run_command(bin_dir() + "/mav_mapper --config " + cfg), {cfg, "mapper.resolution_m", "-1"});
}

TEST(CliErrors, MissionFileWithoutAWorldNamesTheKey) {
  const auto mission = write_file("mission_no_world.yaml", "speed_mps: 1.5\ndistance_m: 10\n");
  expect_one_line_error(run_command(bin_dir() + "/mav fly --mission " + mission), {mission, "key 'world'"});
}

TEST(CliErrors, MissionFasterThanItsPlannerLibraryNamesTheSpeedAndTheLibrary) {
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  const auto mission = write_file("mission_too_fast.yaml", "world: " + src + "/config/world/forest_high.yaml\nspeed_mps: 3\n");
  expect_one_line_error(run_command(bin_dir() + "/mav fly --mission " + mission + " --dry-run --out " +
                                    ::testing::TempDir() + "/too_fast"),
                        {mission, "key 'speed_mps'", "1.5 m/s", "library.txt", "got 3"});
  // With the library built for it, the same speed is accepted (a dry run writes the files only).
  const auto fast = run_command(bin_dir() + "/mav fly --mission " + src + "/config/missions/high_density_3mps.yaml --dry-run --out " +
                                ::testing::TempDir() + "/fast_ok");
  EXPECT_EQ(fast.exit_code, 0) << fast.err;
}

TEST(CliErrors, ASpeedGivenOutsideTheMissionIsCheckedAgainstItsLibraryToo) {
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  expect_one_line_error(run_command(bin_dir() + "/mav fly --mission " + src + "/config/missions/demo.yaml --speed 3 --dry-run --out " +
                                    ::testing::TempDir() + "/too_fast_cli"),
                        {"command line", "--speed", "1.5 m/s", "library.txt", "got 3"});
  const auto campaign = write_file("campaign_too_fast.yaml", "densities:\n  high: " + src +
                                                                 "/config/missions/high_density.yaml\nmodes: [multi]\n"
                                                                 "seeds: [1]\ndistance_per_flight_m: 10\n"
                                                                 "min_distance_per_cell_m: 10\nspeed_mps: 3\n");
  expect_one_line_error(run_command(bin_dir() + "/mav eval flight --campaign " + campaign + " --out " +
                                    ::testing::TempDir() + "/too_fast_campaign"),
                        {campaign, "speed_mps", "1.5 m/s", "got 3"});
}

TEST(CliErrors, FlyRefusesAnUnknownMode) {
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  const auto r = run_command(bin_dir() + "/mav fly --mission " + src + "/config/missions/demo.yaml --mode dead_reckoning");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("multi"), std::string::npos) << r.err;  // the allowed modes are listed
}

TEST(CliErrors, EveryExecutableHasHelp) {
  for (const std::string exe : {"mav", "mav_sensors", "mav_monitor", "mav_sim", "mav_state_estimator", "mav_controller",
                                 "mav_direct_vo", "mav_mapper", "mav_planner"}) {
    const auto r = run_command(bin_dir() + "/" + exe + " --help");
    EXPECT_EQ(r.exit_code, 0) << exe;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << exe;
  }
}
