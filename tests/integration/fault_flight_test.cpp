// End to end: components killed in the middle of a realtime flight (`mav fly --fault`), the
// launcher restarting them by the deploy file's policy. The state estimator is SIGKILLed 12 s in
// and must come back in the same world frame (its checkpoint and the sensors' history), the
// planner 24 s in; the flight must go on to its distance with no contact, each fault seen to
// rejoin and the flight to resume. No timing bounds here (a loaded machine is slower; the figures
// come from `mav eval faults`, docs/results.md): what is checked is that it recovers at all, and
// in the right frame.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "process.hpp"

TEST(FaultFlight, KilledEstimatorAndPlannerRejoinAndTheFlightGoesOnInTheSameFrame) {
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  const std::string out = ::testing::TempDir() + "/fault_flight_" + std::to_string(::getpid());
  const auto fly = [&] {
    std::filesystem::remove_all(out);
    return mav::test::run_command(mav::test::bin_dir() + "/mav fly --mission " + src +
                                  "/config/missions/demo.yaml --distance 40 --seed 1 "
                                  "--fault kill:state_estimator@12 --fault kill:planner@24 --out " + out + " --json");
  };
  auto r = fly();
  // Fast DDS 2.9 (Debian, assertions on) aborts now and then in a lease-duration timer of a
  // remote participant whose proxy has been cleared (PDP::check_remote_participant_liveliness,
  // "GUID_t::unknown() != remote_participant_data->m_guid"): seen once, in the sensors process as
  // the launcher began stopping this flight's components (a fresh-clone CI run, session 11; 0 of
  // the reruns since). That abort, inside the library and only that one, earns one more flight;
  // anything else fails at once.
  if (r.exit_code != 0) {
    const std::string log = mav::test::slurp(out + "/flight.log");
    if (log.find("check_remote_participant_liveliness") != std::string::npos &&
        log.find("Assertion") != std::string::npos) {
      std::printf("[ note     ] Fast DDS's lease-timer assertion ended a component (docs/results.md): flying again\n");
      r = fly();
    }
  }
  ASSERT_EQ(r.exit_code, 0) << r.err << "\n" << mav::test::slurp(out + "/flight.log");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end"], "distance reached") << r.out;
  EXPECT_EQ(j["contacts"].get<int>(), 0) << r.out;
  ASSERT_EQ(j["faults"].size(), 2u) << r.out;
  for (const auto& f : j["faults"]) {
    EXPECT_TRUE(f["rejoin_s"].is_number()) << f.value("fault", "") << " never rejoined: " << f.dump();
    EXPECT_TRUE(f["resume_s"].is_number()) << f.value("fault", "") << " never resumed: " << f.dump();
  }
  // A restart from the origin would put the estimate ~15 m (the distance flown by then) from the
  // truth; resumed from its checkpoint it stays within metres even when a loaded machine delivers the
  // history late (measured: 0.3 m on a quiet machine, 1.7 m with the cores oversubscribed).
  EXPECT_LT(j["estimate_drift"]["max_position_error_m"].get<double>(), 5.0) << j["estimate_drift"].dump();
  const std::string log = mav::test::slurp(out + "/flight.log");
  EXPECT_NE(log.find("resumed after"), std::string::npos) << "the estimator did not resume from its checkpoint";
  EXPECT_NE(log.find("fault: sending signal 9"), std::string::npos);
}
