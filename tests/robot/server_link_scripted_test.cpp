// vfreg-robot's server link in process against a scripted Fixtures service on loopback: how far
// the start looks back for a version fit to render, and that each upload reports its own outcome,
// never the previous one's.

#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "scripted_fixtures.hpp"
#include "server_link.hpp"
#include "support/eventually.hpp"

namespace vfreg::robot::app {
namespace {

using robot::testing::Script;
using robot::testing::ScriptedServer;
using robot::testing::version;
using vfreg::testing::eventually;

constexpr auto kPatience = std::chrono::seconds(20);  // loopback calls take ms

RobotConfig config_for(const ScriptedServer& s) {
  RobotConfig c;
  c.server = s.target();
  c.model = "m";
  c.watch_backoff_s = 0.1;
  return c;
}

int slot_version(FixtureSlot& slot) {
  const auto f = slot.current_shared();
  return f ? f->version : -1;
}

// A scan for UpdateFixture (the fake does not look at it).
geometry::PointSet some_scan() {
  geometry::PointSet s;
  s.points = geometry::Points::Random(20, 3);
  return s;
}

// Version 1 renders, 2 to 20 are suspect and 20 is the latest: the start looks at 19 back to 4
// (16 versions), finds none, and starts on the a-priori model; version 1 is never asked for.
TEST(ServerLinkStart, LooksBackAtMostSixteenVersions) {
  Script script;
  script.stored = {version(1, v1::FIT_OK)};
  for (int v = 2; v <= 20; ++v) script.stored.push_back(version(v, v1::FIT_SUSPECT, "gap 0.001"));
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const RobotConfig c = config_for(fake);
  FixtureSlot slot;
  ServerLink link(c, slot, Placement{});
  link.start();
  ASSERT_TRUE(eventually([&] { return fake.service.watch_after.load() >= 0; }, kPatience));
  EXPECT_EQ(fake.service.watch_after.load(), 20);  // the watch goes on after the latest
  EXPECT_EQ(link.latest_version(), 0);
  EXPECT_EQ(slot_version(slot), 0);
  std::vector<int> asked = {0};
  for (int v = 19; v >= 4; --v) asked.push_back(v);
  EXPECT_EQ(fake.service.asked(), asked);
  EXPECT_EQ(fake.service.models.load(), 1);
  EXPECT_EQ(link.fixtures_suspect(), 17);  // 20, then 19 to 4
  EXPECT_EQ(link.suspect_versions().latest.size(), 17u);
  EXPECT_EQ(link.suspect_versions().earlier, 0);
  EXPECT_EQ(link.gave_up(), "");
  link.stop();
}

// The walk back stops at the newest version that builds: 3 fails the fixture check (refused), 2
// renders, 1 is not asked for.
TEST(ServerLinkStart, StartsOnTheNewestEarlierVersionThatBuilds) {
  Script script;
  v1::FixtureVersion bad = version(3, v1::FIT_OK);
  bad.mutable_mesh()->clear_faces();
  script.stored = {version(1, v1::FIT_OK), version(2, v1::FIT_UNCHECKED), bad,
                   version(4, v1::FIT_SUSPECT, "gap 0.001")};
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const RobotConfig c = config_for(fake);
  FixtureSlot slot;
  ServerLink link(c, slot, Placement{});
  link.start();
  ASSERT_TRUE(eventually([&] { return fake.service.watch_after.load() >= 0; }, kPatience));
  EXPECT_EQ(fake.service.watch_after.load(), 4);
  EXPECT_EQ(slot_version(slot), 2);
  EXPECT_EQ(fake.service.asked(), (std::vector<int>{0, 3, 2}));
  EXPECT_EQ(fake.service.models.load(), 0);
  EXPECT_EQ(link.fixtures_suspect(), 1);
  EXPECT_EQ(link.fixtures_refused(), 1);
  link.stop();
}

// A suspect upload, then a failed one, then a good one (batches of an exploration): each reports
// its own outcome, while it runs as when it is done.
TEST(ServerLinkUpload, EachUploadReportsItsOwnOutcome) {
  Script script;
  script.updates = {version(1, v1::FIT_SUSPECT, "gap 0.001"), std::nullopt, version(2, v1::FIT_OK)};
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const RobotConfig c = config_for(fake);
  FixtureSlot slot;
  ServerLink link(c, slot, Placement{});
  const auto done = [&] { return link.upload_state() != ServerLink::Upload::running; };

  link.upload(some_scan());
  ASSERT_TRUE(eventually(done, kPatience));
  ASSERT_EQ(link.upload_state(), ServerLink::Upload::done) << link.upload_error();
  EXPECT_TRUE(link.upload_suspect());
  EXPECT_FALSE(link.upload_accepted());
  EXPECT_EQ(link.uploaded_version(), 1);

  fake.service.hold_updates = true;  // the second waits at the server until let go
  link.upload(some_scan());
  ASSERT_TRUE(eventually([&] { return fake.service.updates_called.load() == 2; }, kPatience));
  EXPECT_EQ(link.upload_state(), ServerLink::Upload::running);
  EXPECT_FALSE(link.upload_suspect());
  EXPECT_EQ(link.uploaded_version(), 0);
  fake.service.hold_updates = false;
  ASSERT_TRUE(eventually(done, kPatience));
  EXPECT_EQ(link.upload_state(), ServerLink::Upload::failed);
  EXPECT_FALSE(link.upload_suspect());
  EXPECT_FALSE(link.upload_accepted());
  EXPECT_FALSE(link.upload_timed_out());
  EXPECT_EQ(link.uploaded_version(), 0);
  EXPECT_NE(link.upload_error().find("scripted refusal"), std::string::npos) << link.upload_error();

  link.upload(some_scan());
  ASSERT_TRUE(eventually(done, kPatience));
  ASSERT_EQ(link.upload_state(), ServerLink::Upload::done) << link.upload_error();
  EXPECT_FALSE(link.upload_suspect());
  EXPECT_TRUE(link.upload_accepted());
  EXPECT_EQ(link.upload_error(), "");
  EXPECT_EQ(link.uploaded_version(), 2);
  EXPECT_EQ(slot_version(slot), 2);
  EXPECT_EQ(link.fixtures_suspect(), 1);
  link.stop();
}

}  // namespace
}  // namespace vfreg::robot::app
