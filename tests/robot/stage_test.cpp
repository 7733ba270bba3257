// The Cartesian stage backend (ctest -R stage): protocol v1 encoding against known bytes and bad
// input, and the StageClient against vfreg-stage-sim's server on loopback.

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "stage_server.hpp"
#include "support/allocation_counter.hpp"
#include "support/eventually.hpp"
#include "vfreg/robot/hw/cartesian/stage_client.hpp"
#include "vfreg/robot/hw/cartesian/stage_protocol.hpp"
#include "vfreg/robot/hw/net/udp.hpp"

namespace vfreg::robot::cartesian {
namespace {

using namespace std::chrono_literals;

TEST(StageProtocol, HeaderIsLittleEndianAsDocumented) {
  Command c;
  c.sequence = 0x01020304;
  c.mode = CommandMode::velocity_force;
  c.velocity = Vec3(1.0, -2.0, 0.5);
  const CommandBytes b = encode(c);
  // "VFST", version 1, type 2, the sequence, the size 104 — each little-endian.
  const std::uint8_t head[16] = {'V', 'F', 'S', 'T', 1, 0, 2, 0, 4, 3, 2, 1, 104, 0, 0, 0};
  for (int i = 0; i < 16; ++i) EXPECT_EQ(b[i], head[i]) << i;
  // 1.0 as an IEEE double, little-endian, at the velocity's offset (16 + 8 + 8).
  const std::uint8_t one[8] = {0, 0, 0, 0, 0, 0, 0xf0, 0x3f};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(b[32 + i], one[i]);
}

TEST(StageProtocol, RoundTripsEveryMessage) {
  Feedback f;
  f.sequence = 77;
  f.time = 12.5;
  f.position = Vec3(0.01, -0.02, 0.03);
  f.velocity = Vec3(-1e-3, 2e-3, 0);
  f.force = Vec3(0.1, 0.2, -0.7);
  f.state = OperatingState::fault;
  f.homed = true;
  f.force_valid = true;
  f.position_valid = false;
  const FeedbackBytes fb = encode(f);
  const auto g = decode_feedback(fb.data(), fb.size());
  ASSERT_TRUE(g);
  EXPECT_EQ(g->sequence, 77u);
  EXPECT_EQ(g->time, 12.5);
  EXPECT_EQ(g->position, f.position);
  EXPECT_EQ(g->velocity, f.velocity);
  EXPECT_EQ(g->force, f.force);
  EXPECT_EQ(g->state, OperatingState::fault);
  EXPECT_TRUE(g->homed && g->force_valid && !g->position_valid);
  Command c;
  c.mode = CommandMode::position;
  c.position = Vec3(1, 2, 3);
  c.force = Vec3(0, 0, -0.7);
  const CommandBytes cb = encode(c);
  const auto d = decode_command(cb.data(), cb.size());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->mode, CommandMode::position);
  EXPECT_EQ(d->position, c.position);
  EXPECT_EQ(d->force, c.force);
  const StateCommandBytes sb = encode(StateCommand::disable, 9);
  EXPECT_EQ(decode_state_command(sb.data(), sb.size()), StateCommand::disable);
  EXPECT_EQ(message_type(sb.data(), sb.size()), MessageType::state_command);
}

TEST(StageProtocol, RejectsWhatIsNotVersionOne) {
  Feedback f;
  f.position_valid = true;
  FeedbackBytes b = encode(f);
  EXPECT_FALSE(decode_feedback(b.data(), b.size() - 1));  // truncated
  EXPECT_FALSE(decode_feedback(nullptr, 0));
  EXPECT_FALSE(decode_command(b.data(), b.size()));       // a feedback is no command
  FeedbackBytes bad = b;
  bad[0] = 'X';  // magic
  EXPECT_FALSE(decode_feedback(bad.data(), bad.size()));
  bad = b;
  bad[4] = 2;  // version 2
  EXPECT_FALSE(decode_feedback(bad.data(), bad.size()));
  bad = b;
  bad[12] = 100;  // the size field disagrees
  EXPECT_FALSE(decode_feedback(bad.data(), bad.size()));
  bad = b;
  for (int i = 0; i < 8; ++i) bad[24 + i] = 0xff;  // position x: NaN
  EXPECT_FALSE(decode_feedback(bad.data(), bad.size()));
  bad = b;
  bad[96] = 9;  // state 9
  EXPECT_FALSE(decode_feedback(bad.data(), bad.size()));
  Command c;
  CommandBytes cb = encode(c);
  cb[24] = 7;  // mode 7
  EXPECT_FALSE(decode_command(cb.data(), cb.size()));
  StateCommandBytes sb = encode(StateCommand::enable, 1);
  sb[16] = 5;
  EXPECT_FALSE(decode_state_command(sb.data(), sb.size()));
}

// --- the client against the stage simulator's server

struct Rig {
  std::unique_ptr<app::StageServer> server;
  std::unique_ptr<StageClient> client;
  explicit Rig(app::StageServerOptions o = {}) {
    o.listen = "127.0.0.1:0";
    server = std::make_unique<app::StageServer>(o);
    server->start();
    StageClientOptions c;
    c.address = server->address().str();
    client = std::make_unique<StageClient>(c);
    client->start();
  }
};

// Polls every 2 ms: several of these conditions are read-and-check cycles of an arm.
template <class Pred>
bool wait_for(Pred&& p, std::chrono::milliseconds limit = 3000ms) {
  return vfreg::testing::eventually(std::forward<Pred>(p), limit, 2ms);
}

TEST(StageClient, StateRoundTripAndVelocityCommandsMoveTheStage) {
  Rig r;
  ASSERT_TRUE(wait_for([&] { return r.client->not_ready_reason().empty(); })) << r.client->not_ready_reason();
  r.client->read(0.0);
  EXPECT_EQ(r.client->operating_state(), OperatingState::enabled);
  EXPECT_GT(r.client->measured_time(), 0.0);
  EXPECT_NEAR((r.client->measured_cp().translation() - r.server->position()).norm(), 0.0, 1e-4);
  // 10 mm/s along x for 0.5 s: about 5 mm (the velocity loop's rise and friction aside).
  const auto end = std::chrono::steady_clock::now() + 500ms;
  while (std::chrono::steady_clock::now() < end) {
    r.client->read(0.0);
    EXPECT_EQ(r.client->servo_cv(linear_twist(Vec3(0.01, 0, 0))), Status::ok);
    r.client->write(0.0);
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_NEAR(r.server->position().x(), 0.005, 0.0015);
  ASSERT_TRUE(wait_for([&] { r.client->read(0.0); return r.client->measured_cp().translation().x() > 0.003; }));
  EXPECT_GT(r.server->stats().commands, 100u);
  const StageStats s = r.client->stats();
  EXPECT_EQ(s.malformed, 0u);
  EXPECT_GT(s.received, 100u);
  // Commands stop: the stage holds (it times out to hold), the client keeps it streaming.
  const double x = r.server->position().x();
  std::this_thread::sleep_for(300ms);
  EXPECT_NEAR(r.server->position().x(), x, 0.001);
  EXPECT_GE(r.server->stats().timeouts, 1u);
  EXPECT_TRUE(r.client->not_ready_reason().empty());
}

TEST(StageClient, WaitsForEnabledAndHomedAndSaysWhy) {
  app::StageServerOptions o;
  o.enabled = false;
  Rig r(o);
  ASSERT_TRUE(wait_for([&] { return r.client->not_ready_reason().find("not ENABLED") != std::string::npos; }))
      << r.client->not_ready_reason();
  r.client->read(0.0);
  EXPECT_EQ(r.client->servo_cv(linear_twist(Vec3(0.01, 0, 0))), Status::not_ready);
  r.client->send_state_command(StateCommand::enable);
  ASSERT_TRUE(wait_for([&] { return r.client->not_ready_reason().empty(); }));
  app::StageServerOptions n;
  n.homed = false;
  Rig h(n);
  ASSERT_TRUE(wait_for([&] { return h.client->not_ready_reason().find("not homed") != std::string::npos; }));
}

TEST(StageClient, SilenceIsStaleAndGarbageIsCounted) {
  app::StageServerOptions o;
  o.silent_after_s = 0.4;
  Rig r(o);
  ASSERT_TRUE(wait_for([&] { return r.client->not_ready_reason().empty(); }));
  ASSERT_TRUE(wait_for([&] { r.client->read(0.0); return r.client->measured_time() == 0.0; }));
  EXPECT_EQ(r.client->force().measured_cf().time, 0.0);
  EXPECT_TRUE(wait_for([&] { return r.client->stats().stale_trips == 1; }));
  EXPECT_NE(r.client->not_ready_reason().find("quiet"), std::string::npos);
  // A peer that sends garbage to the client: counted, dropped.
  net::UdpSocket peer;
  peer.bind(net::resolve("127.0.0.1", 0, "peer"), "peer");
  StageClientOptions c;
  c.address = peer.local().str();
  StageClient client(c);
  client.start();
  std::uint8_t buf[256];
  net::Endpoint from;
  peer.set_receive_timeout(1.0);
  ASSERT_GT(peer.receive(buf, sizeof buf, &from), 0);  // its keep-alive hold
  const auto cmd = decode_command(buf, kCommandBytes);
  ASSERT_TRUE(cmd);
  EXPECT_EQ(cmd->mode, CommandMode::hold);
  const char junk[] = "not a stage datagram";
  peer.send_to(junk, sizeof junk, from);
  Feedback f;
  f.position_valid = true;
  FeedbackBytes b = encode(f);
  b[4] = 9;  // a future version
  peer.send_to(b.data(), b.size(), from);
  EXPECT_TRUE(wait_for([&] { return client.stats().malformed == 2; }));
  EXPECT_EQ(client.stats().received, 0u);
  // Sequence numbers: 5, then 9 (three lost), then 7 (late: reordered, not used).
  f.state = OperatingState::enabled;
  f.homed = true;
  for (const std::uint32_t seq : {5u, 9u, 7u}) {
    f.sequence = seq;
    f.time = seq;
    const FeedbackBytes fb = encode(f);
    peer.send_to(fb.data(), fb.size(), from);
  }
  ASSERT_TRUE(wait_for([&] { return client.stats().reordered == 1; }));
  EXPECT_EQ(client.stats().received, 2u);
  EXPECT_EQ(client.stats().lost, 2u);  // 6 and 8: 7 came after all
  client.read(0.0);
  EXPECT_EQ(client.measured_time(), 9.0);
}

TEST(StageClient, ControlCallsAllocateNothing) {
  Rig r;
  ASSERT_TRUE(wait_for([&] { return r.client->not_ready_reason().empty(); }));
  testing::AllocationScope scope;
  for (int i = 0; i < 500; ++i) {
    r.client->read(0.0);
    (void)r.client->force().measured_cf();
    (void)r.client->servo_cv(linear_twist(Vec3::Zero()));
    (void)r.client->servo_cf(Wrench{});
    r.client->write(0.0);
  }
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace vfreg::robot::cartesian
