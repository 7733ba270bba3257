// A version whose fit check is suspect (the data do not pin the registration, issue 33) is not
// rendered: vfreg-robot against a scripted gRPC Fixtures service on loopback. The version in force
// stays (at the start, the newest earlier version that renders, else the a-priori model), the
// suspect one is counted, logged once and named in the report with its reason; an ok or unchecked
// version after it swaps in as before; a verdict this build does not know makes the version
// undecodable (refused), at the start as on the watch.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scripted_fixtures.hpp"
#include "support/command.hpp"
#include "support/files.hpp"

namespace vfreg::robot {
namespace {

namespace fs = std::filesystem;
using testing::kUnknownVerdict;
using testing::Script;
using testing::ScriptedServer;
using testing::version;

bool has(const std::string& out, const std::string& what) {
  return out.find(what) != std::string::npos;
}

// `hold` on the wall clock for 3 s: the scripted versions all arrive within the first few ms of
// the watch, so their outcome does not depend on the machine's pace.
struct HoldRun {
  std::string out;
  int code = -1;
  nlohmann::json stats, report;
};

HoldRun hold(const ScriptedServer& s, const std::string& name) {
  const fs::path d = vfreg::testing::temp_dir("robot", name);
  HoldRun r;
  r.out = vfreg::testing::run_command(
      std::string(VFREG_ROBOT) + " --scenario hold --duration-s 3 --no-realtime --server " +
          s.target() + " --model m --stats " + (d / "stats.json").string() + " --report " +
          (d / "report.json").string(),
      &r.code);
  if (r.code == 0) {
    r.stats = vfreg::testing::read_json(d / "stats.json");
    r.report = vfreg::testing::read_json(d / "report.json");
  }
  fs::remove_all(d);
  return r;
}

TEST(FixtureRefusal, ASuspectVersionIsNotRenderedAndTheNextGoodOneSwapsIn) {
  const std::string why = "a distinct pose explains the scan nearly as well (gap 0.01)";
  Script script;
  script.stored = {version(1, v1::FIT_OK)};
  script.watch = {version(2, v1::FIT_SUSPECT, why), version(3, kUnknownVerdict),
                  version(4, v1::FIT_OK), version(5, v1::FIT_UNCHECKED)};
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const HoldRun r = hold(fake, "fixture_suspect_watch");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.stats["fixtures_suspect"].get<int>(), 1) << r.out;
  EXPECT_EQ(r.stats["fixtures_refused"].get<int>(), 1) << r.out;  // version 3
  EXPECT_EQ(r.stats["fixture_swaps"].get<int>(), 3) << r.out;     // versions 1, 4 and 5
  EXPECT_TRUE(has(r.out, "fixture version 2 of 'm' is suspect (" + why +
                             "): not rendered; version 1 stays in force"))
      << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 3 of 'm' refused")) << r.out;
  EXPECT_TRUE(has(r.out, "fit_check.verdict: 7")) << r.out;  // the refusal names the field
  EXPECT_FALSE(has(r.out, "fixture version 2 of 'm' swapped in")) << r.out;
  EXPECT_FALSE(has(r.out, "fixture version 3 of 'm' swapped in")) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 4 of 'm' swapped in")) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 5 of 'm' swapped in")) << r.out;  // unchecked: as ever
  EXPECT_EQ(r.report["fixture"]["version_in_force"].get<int>(), 5) << r.report.dump();
  ASSERT_EQ(r.report["fixture"]["suspect"].size(), 1u) << r.report.dump();
  EXPECT_EQ(r.report["fixture"]["suspect"][0]["version"].get<int>(), 2);
  EXPECT_EQ(r.report["fixture"]["suspect"][0]["reason"], why);
  EXPECT_EQ(r.report["fixture"]["refused"].get<int>(), 1);
  EXPECT_EQ(r.stats["fault"]["reason"], "none");
}

// The latest version at the start is suspect: the robot keeps the previous one (version 1), and
// the watch goes on after the latest, where a suspect version changes nothing either.
TEST(FixtureRefusal, ASuspectLatestVersionAtTheStartLeavesTheOneBeforeItInForce) {
  Script script;
  script.stored = {version(1, v1::FIT_OK), version(2, v1::FIT_SUSPECT, "explains 40% of the scan")};
  script.watch = {version(3, v1::FIT_SUSPECT, "gap 0.002")};
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const HoldRun r = hold(fake, "fixture_suspect_start");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(fake.service.models.load(), 0) << r.out;
  EXPECT_EQ(fake.service.asked(), (std::vector<int>{0, 1})) << r.out;
  EXPECT_EQ(fake.service.watch_after.load(), 2);
  EXPECT_TRUE(has(r.out,
                  "fixture version 2 of 'm' is suspect (explains 40% of the scan): not "
                  "rendered; no version is in force yet"))
      << r.out;
  EXPECT_TRUE(has(r.out,
                  "the latest version (2) is not rendered; starting on version 1, the newest "
                  "earlier one that renders"))
      << r.out;
  EXPECT_TRUE(has(r.out,
                  "fixture version 3 of 'm' is suspect (gap 0.002): not rendered; version "
                  "1 stays in force"))
      << r.out;
  EXPECT_EQ(r.stats["fixtures_suspect"].get<int>(), 2) << r.out;
  EXPECT_EQ(r.stats["fixtures_refused"].get<int>(), 0) << r.out;
  EXPECT_EQ(r.stats["fixture_swaps"].get<int>(), 1) << r.out;  // version 1 only
  EXPECT_EQ(r.report["fixture"]["version_in_force"].get<int>(), 1) << r.report.dump();
  ASSERT_EQ(r.report["fixture"]["suspect"].size(), 2u) << r.report.dump();
  EXPECT_EQ(r.report["fixture"]["suspect"][0]["version"].get<int>(), 2);
  EXPECT_EQ(r.report["fixture"]["suspect"][1]["version"].get<int>(), 3);
}

// GetFixture's latest version has a verdict this build does not know: refused (counted, logged
// with the field), as the watch refuses one, and the robot starts on version 1 and watches.
TEST(FixtureRefusal, AnUndecodableLatestVersionAtTheStartIsRefusedAndTheWatchGoesOn) {
  Script script;
  script.stored = {version(1, v1::FIT_OK), version(2, kUnknownVerdict)};
  script.watch = {version(3, v1::FIT_OK)};
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const HoldRun r = hold(fake, "fixture_undecodable_start");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(fake.service.asked(), (std::vector<int>{0, 1})) << r.out;
  EXPECT_EQ(fake.service.watch_after.load(), 2) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 2 of 'm' refused")) << r.out;
  EXPECT_TRUE(has(r.out, "fit_check.verdict: 7")) << r.out;
  EXPECT_TRUE(has(r.out, "starting on version 1, the newest earlier one that renders")) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 1 of 'm' swapped in")) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 3 of 'm' swapped in")) << r.out;
  EXPECT_FALSE(has(r.out, "no fixture")) << r.out;  // the link did not give up
  EXPECT_EQ(r.stats["fixtures_refused"].get<int>(), 1) << r.out;
  EXPECT_EQ(r.stats["fixtures_suspect"].get<int>(), 0) << r.out;
  EXPECT_EQ(r.stats["fixture_swaps"].get<int>(), 2) << r.out;  // version 1, then version 3
  EXPECT_EQ(r.report["fixture"]["version_in_force"].get<int>(), 3) << r.report.dump();
  EXPECT_EQ(r.report["fixture"]["refused"].get<int>(), 1);
}

// No version fit to render at the start (suspect, undecodable, suspect): the a-priori model
// (version 0) instead, and the watch goes on after the latest.
TEST(FixtureRefusal, NoVersionFitToRenderAtTheStartLeavesTheAPrioriModelInForce) {
  Script script;
  script.stored = {version(1, v1::FIT_SUSPECT, "gap 0.001"), version(2, kUnknownVerdict),
                   version(3, v1::FIT_SUSPECT, "explains 40% of the scan")};
  script.watch = {version(4, v1::FIT_OK)};
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const HoldRun r = hold(fake, "fixture_suspect_none");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(fake.service.models.load(), 1);
  EXPECT_EQ(fake.service.asked(), (std::vector<int>{0, 2, 1})) << r.out;
  EXPECT_EQ(fake.service.watch_after.load(), 3);
  EXPECT_TRUE(has(r.out,
                  "fixture version 3 of 'm' is suspect (explains 40% of the scan): not "
                  "rendered; no version is in force yet"))
      << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 2 of 'm' refused")) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 1 of 'm' is suspect (gap 0.001)")) << r.out;
  EXPECT_TRUE(has(r.out,
                  "the latest version (3) is not rendered, nor is any of the 2 before it (at "
                  "most 16 are looked at); starting on the a-priori model (version 0)"))
      << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 0 of 'm' swapped in")) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 4 of 'm' swapped in")) << r.out;
  EXPECT_EQ(r.stats["fixtures_suspect"].get<int>(), 2) << r.out;
  EXPECT_EQ(r.stats["fixtures_refused"].get<int>(), 1) << r.out;
  EXPECT_EQ(r.stats["fixture_swaps"].get<int>(), 2) << r.out;  // version 0, then version 4
  EXPECT_EQ(r.report["fixture"]["version_in_force"].get<int>(), 4);
  ASSERT_EQ(r.report["fixture"]["suspect"].size(), 2u) << r.report.dump();
  EXPECT_EQ(r.report["fixture"]["suspect"][0]["version"].get<int>(), 3);  // in the order seen
  EXPECT_EQ(r.report["fixture"]["suspect"][1]["version"].get<int>(), 1);
}

// Many suspect versions: the report lists the latest 64 with their reasons, capped at 300 bytes
// (whole UTF-8 characters, or the JSON could not be written), and counts the rest; each is
// counted once, and the good one after them swaps in.
TEST(FixtureRefusal, TheReportListsTheLatestSuspectVersionsAndCountsTheRest) {
  std::string long_reason;
  while (long_reason.size() < 1000) long_reason += "σ² too large; ";  // two-byte characters
  Script script;
  script.stored = {version(1, v1::FIT_OK)};
  for (int v = 2; v <= 71; ++v) script.watch.push_back(version(v, v1::FIT_SUSPECT, long_reason));
  script.watch.push_back(version(72, v1::FIT_OK));
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const HoldRun r = hold(fake, "fixture_suspect_many");
  ASSERT_EQ(r.code, 0) << r.out.substr(0, 4000);
  EXPECT_EQ(r.stats["fixtures_suspect"].get<int>(), 70);
  EXPECT_EQ(r.stats["fixture_swaps"].get<int>(), 2);  // versions 1 and 72
  const nlohmann::json& f = r.report["fixture"];
  EXPECT_EQ(f["version_in_force"].get<int>(), 72);
  ASSERT_EQ(f["suspect"].size(), 64u);
  EXPECT_EQ(f["suspect_not_listed"].get<int>(), 6);
  EXPECT_EQ(f["suspect"][0]["version"].get<int>(), 8);
  EXPECT_EQ(f["suspect"][63]["version"].get<int>(), 71);
  const std::string kept = f["suspect"][0]["reason"];
  EXPECT_LE(kept.size(), 300u);
  EXPECT_GE(kept.size(), 290u);
  EXPECT_EQ(kept.substr(kept.size() - 3), "…");
  EXPECT_EQ(long_reason.substr(0, kept.size() - 3), kept.substr(0, kept.size() - 3));
}

// `full` whose update comes back suspect (and is brought by the watch as well): the run ends on
// its own at once (exit 1, as for an update refused by the fixture check: nothing was traced),
// the report says "suspect" and names version 1 with its reason, version 0 stays in force and
// the version is counted once. The simulated clock: loop time stands still while the server is
// awaited.
TEST(FixtureRefusal, AFullRunWhoseUpdateIsSuspectEndsOnThePreviousVersion) {
  const std::string why = "residual 2.4 mm against the scan's roughness 0.3 mm";
  Script script;  // no version yet: the a-priori model
  script.updates = {version(1, v1::FIT_SUSPECT, why)};
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const fs::path d = vfreg::testing::temp_dir("robot", "fixture_suspect_full");
  int code = 0;
  const std::string out = vfreg::testing::run_command(
      std::string(VFREG_ROBOT) +
          " --clock sim --slave stage --scenario full --scan-region 10,10,30,20 --scan-spacing 5"
          " --no-realtime --server " +
          fake.target() + " --model m --stats " + (d / "stats.json").string() + " --report " +
          (d / "report.json").string(),
      &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_EQ(fake.service.updates.load(), 1) << out;
  const nlohmann::json r = vfreg::testing::read_json(d / "report.json");
  const nlohmann::json s = vfreg::testing::read_json(d / "stats.json");
  EXPECT_EQ(r["full"]["update"], "suspect") << r.dump();
  EXPECT_EQ(r["full"]["uploaded_version"].get<int>(), 1);
  EXPECT_EQ(r["full"]["fixture_versions_seen"].get<int>(), 0);
  EXPECT_FALSE(r.contains("trace"));
  EXPECT_EQ(r["fixture"]["version_in_force"].get<int>(), 0) << r.dump();
  ASSERT_EQ(r["fixture"]["suspect"].size(), 1u) << r.dump();
  EXPECT_EQ(r["fixture"]["suspect"][0]["version"].get<int>(), 1);
  EXPECT_EQ(r["fixture"]["suspect"][0]["reason"], why);
  EXPECT_EQ(r["safe_stop"]["reason"], "end") << r.dump();
  EXPECT_EQ(r["fault"], "none");
  EXPECT_EQ(s["fixtures_suspect"].get<int>(), 1) << out;
  EXPECT_EQ(s["fixture_swaps"].get<int>(), 1) << out;  // the a-priori model only
  EXPECT_TRUE(has(out, "UpdateFixture: version 1 is suspect; not traced; version 0 stays in force"))
      << out;
  fs::remove_all(d);
}

}  // namespace
}  // namespace vfreg::robot
