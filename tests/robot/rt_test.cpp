// The real-time executive: buffers and queues, the histogram's percentiles, loops at rate with
// their counts, the watchdog on a frozen loop, and the fixture hand-over under a running reader.

#include <gtest/gtest.h>

#include <pthread.h>

#include <cmath>
#include <thread>
#include <vector>

#include "flat_fixture.hpp"
#include "vfreg/robot/model/fixture_slot.hpp"
#include "vfreg/robot/rt/cycle_guard.hpp"
#include "vfreg/robot/rt/executive.hpp"
#include "vfreg/robot/rt/handoff.hpp"
#include "vfreg/robot/rt/latest_value.hpp"
#include "vfreg/robot/rt/rt_thread.hpp"
#include "vfreg/robot/rt/spsc_queue.hpp"
#include "vfreg/robot/rt/watchdog.hpp"

namespace vfreg::robot {
namespace {

struct Pair {
  long a = 0, b = 0;  // written together: a torn read shows as a != b
};

TEST(LatestValue, ReaderGetsWholeNewestValues) {
  rt::LatestValue<Pair> buf;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (long i = 1; i <= 200000; ++i) buf.write({i, i});
    done = true;
  });
  long last = 0, torn = 0, backwards = 0;
  while (!done.load()) {
    Pair p;
    buf.read(p);
    torn += p.a != p.b;
    backwards += p.a < last;
    last = p.a;
  }
  writer.join();
  Pair p;
  EXPECT_TRUE(buf.read(p) || p.a == 200000);
  EXPECT_EQ(p.a, 200000);
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(backwards, 0);
  EXPECT_FALSE(buf.read(p));  // nothing new
}

TEST(SpscQueue, KeepsOrderAndCountsDrops) {
  rt::SpscQueue<int, 8> q;
  for (int i = 0; i < 10; ++i) q.try_push(i);
  EXPECT_EQ(q.dropped(), 2u);
  int v = -1;
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(q.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.try_pop(v));
  std::thread producer([&] {
    for (int i = 0; i < 100000; ++i)
      while (!q.try_push(i)) std::this_thread::yield();
  });
  int expect = 0;
  while (expect < 100000) {
    if (q.try_pop(v)) {
      ASSERT_EQ(v, expect++);
    }
  }
  producer.join();
}

TEST(DurationHistogram, PercentilesOfKnownSamples) {
  rt::DurationHistogram h;
  for (int i = 1; i <= 1000; ++i) h.record(i * 1000);  // 1..1000 µs
  const rt::Percentiles p = h.percentiles();
  EXPECT_EQ(p.count, 1000u);
  EXPECT_NEAR(p.p50, 501, 2);
  EXPECT_NEAR(p.p99, 991, 11);
  EXPECT_DOUBLE_EQ(p.max, 1000.0);
  h.record(50'000'000);  // 50 ms: the coarse bins
  EXPECT_DOUBLE_EQ(h.percentiles().max, 50'000.0);
}

struct Counter final : rt::CycleTask {
  std::atomic<int> n{0};
  double last_dt = 0.0;
  void cycle(const rt::CycleContext& c) override {
    ++n;
    last_dt = c.dt_s;
  }
};

// Records the base tick of every cycle it runs (its nominal time at the loop's rate), into room
// made before the loop starts: a cycle must not allocate.
struct TickLog final : rt::CycleTask {
  TickLog(std::size_t room, double rate_hz) : ticks(room), rate_hz(rate_hz) {}
  std::vector<long> ticks;
  double rate_hz;
  std::size_t n = 0;
  double last_dt = 0.0;
  void cycle(const rt::CycleContext& c) override {
    if (n < ticks.size()) ticks[n++] = std::lround(c.time_s * rate_hz);
    last_dt = c.dt_s;
  }
};

TEST(RtThread, RunsTasksAtTheirDividers) {
  rt::RtThreadOptions o;
  o.rate_hz = 1000;
  o.realtime = false;
  rt::RtThread t(o);
  TickLog every(4000, o.rate_hz), third(4000, o.rate_hz);
  rt::LoopStats s1("a", 1000), s3("b", 1000.0 / 3);
  t.add(&every, &s1, 1);
  t.add(&third, &s3, 3, 1);
  t.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  t.stop();
  const auto c1 = s1.cycles.load(), c3 = s3.cycles.load();
  ASSERT_LT(c1, every.ticks.size());
  EXPECT_EQ(every.n, c1);
  EXPECT_EQ(third.n, c3);
  EXPECT_GT(c1 + s1.overruns.load(), 500u);  // 600 ms at 1 kHz: every tick run or counted missed
  // The divided task ran at exactly the ticks ≡ 1 (mod 3) that the base task ran at. A loaded
  // machine skips ticks (counted as overruns), so the counts' ratio is 3 only where nothing was
  // skipped; a skip pattern in step with the divider can take it anywhere. The ticks cannot.
  std::vector<long> due;
  for (std::size_t i = 0; i < every.n; ++i) {
    if (i > 0) {
      EXPECT_GT(every.ticks[i], every.ticks[i - 1]);
    }
    if (every.ticks[i] % 3 == 1) due.push_back(every.ticks[i]);
  }
  EXPECT_EQ(std::vector<long>(third.ticks.begin(), third.ticks.begin() + third.n), due);
  EXPECT_GT(third.n, 0u);
  EXPECT_DOUBLE_EQ(third.last_dt, 0.003);
  EXPECT_DOUBLE_EQ(every.last_dt, 0.001);
  EXPECT_EQ(s1.lateness.count(), c1);
  EXPECT_THROW(t.add(&every, &s1), std::logic_error);
}

// Appends (which thread, its clock's ns) of each cycle to a shared log sized before the run.
struct OrderLog final : rt::CycleTask {
  OrderLog(int id, std::vector<std::pair<int, std::int64_t>>& log, std::size_t& n)
      : id(id), log(log), n(n) {}
  int id;
  std::vector<std::pair<int, std::int64_t>>& log;
  std::size_t& n;
  void cycle(const rt::CycleContext& c) override {
    if (n < log.size()) log[n++] = {id, c.now_ns};
  }
};

// The simulated clock: two threads at 1.5 kHz and 1 kHz run on the caller's thread in deadline
// order (the first added first at a tie), exactly the cycles due, at their nominal times, with
// nothing recorded as late; the same run twice is the same run.
TEST(Executive, SimulatedClockRunsEveryThreadsCyclesInDeadlineOrder) {
  auto run = []() -> std::vector<std::pair<int, std::int64_t>> {
    rt::RtThreadOptions fast, slow;
    fast.rate_hz = 1500;
    slow.rate_hz = 1000;
    fast.realtime = slow.realtime = false;
    rt::RtThread a(fast), b(slow);
    std::vector<std::pair<int, std::int64_t>> log(20000);
    std::size_t n = 0;
    OrderLog la(0, log, n), lb(1, log, n), lb2(2, log, n);
    TickLog ticks(4000, 1000);
    rt::LoopStats sa("a", 1500), sb("b", 1000), sb2("b2", 500), st("t", 1000);
    a.add(&la, &sa);
    b.add(&lb, &sb);
    b.add(&lb2, &sb2, 2, 1);
    b.add(&ticks, &st);
    rt::Executive ex(rt::ClockKind::sim);
    ex.add(a);
    ex.add(b);
    ex.start();
    EXPECT_THROW(a.add(&la, &sa), std::logic_error);  // configuration is over
    for (int i = 0; i < 100; ++i) ex.advance(0.010);  // 1 s of loop time
    EXPECT_EQ(ex.now_ns(), 1'000'000'000);
    EXPECT_FALSE(a.running());  // no thread of its own
    EXPECT_EQ(sa.cycles.load(), 1501u);  // t = 0 … 1 s inclusive
    EXPECT_EQ(sb.cycles.load(), 1001u);
    EXPECT_EQ(sb2.cycles.load(), 500u);  // the odd ticks
    EXPECT_EQ(sa.lateness.count(), 0u);
    EXPECT_EQ(sa.overruns.load() + sb.overruns.load(), 0u);
    EXPECT_EQ(sa.compute.count(), sa.cycles.load());
    for (std::size_t i = 0; i < 1001; ++i) EXPECT_EQ(ticks.ticks[i], static_cast<long>(i));
    log.resize(n);
    for (std::size_t i = 1; i < log.size(); ++i) {
      EXPECT_LE(log[i - 1].second, log[i].second) << i;
      if (log[i - 1].second == log[i].second) {
        EXPECT_LE(log[i - 1].first, log[i].first) << i;
      }
    }
    EXPECT_EQ(log[0], (std::pair<int, std::int64_t>{0, 0}));
    EXPECT_EQ(log[1], (std::pair<int, std::int64_t>{1, 0}));
    // The 1.5 kHz and 1 kHz deadlines meet every 2 ms, to the nanosecond, to the end of the run.
    int ties = 0;
    for (std::size_t i = 1; i < log.size(); ++i)
      if (log[i - 1].second == log[i].second && log[i - 1].first == 0) ++ties;
    EXPECT_EQ(ties, 501);
    ex.stop();
    ex.advance(1.0);  // stopped: nothing more runs
    EXPECT_EQ(sa.cycles.load(), 1501u);
    return log;
  };
  EXPECT_EQ(run(), run());
  rt::Executive ex(rt::ClockKind::sim);
  EXPECT_THROW(ex.advance(0.01), std::logic_error);  // before start
  rt::RtThreadOptions o;
  o.realtime = false;
  rt::RtThread own(o);
  own.start();
  EXPECT_THROW(ex.add(own), std::logic_error);  // a thread on its own is no simulated one
  own.stop();
  ex.start();
  EXPECT_THROW(ex.advance(std::nan("")), std::invalid_argument);
  EXPECT_THROW(ex.advance(-1.0), std::invalid_argument);
}

// The wall clock: the same threads on threads of their own, at a common first deadline; advance
// is a sleep.
TEST(Executive, WallClockRunsTheThreadsOnTheirOwn) {
  rt::RtThreadOptions o;
  o.rate_hz = 1000;
  o.realtime = false;
  rt::RtThread a(o);
  Counter c;
  rt::LoopStats s("a", 1000);
  a.add(&c, &s);
  rt::Executive ex(rt::ClockKind::wall);
  ex.add(a);
  ex.start();
  EXPECT_TRUE(a.running());
  ex.advance(0.2);
  ex.stop();
  EXPECT_FALSE(a.running());
  EXPECT_GT(c.n.load() + static_cast<int>(s.overruns.load()), 100);
  EXPECT_EQ(s.lateness.count(), s.cycles.load());
  EXPECT_EQ(rt::parse_clock("sim"), rt::ClockKind::sim);
  EXPECT_EQ(rt::parse_clock("wall"), rt::ClockKind::wall);
  EXPECT_FALSE(rt::parse_clock("Sim"));
}

TEST(Watchdog, TripsOnAFrozenLoopAndStaysTrippedUntilCleared) {
  rt::RtThreadOptions o;
  o.rate_hz = 500;
  o.realtime = false;
  rt::RtThread t(o);
  Counter task;
  rt::LoopStats s("frozen", 500);
  t.add(&task, &s);
  rt::FaultLatch latch;
  rt::WatchdogOptions w;
  w.min_stall_s = 0.05;
  rt::Watchdog dog({&s}, latch, w);
  t.start();
  dog.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(latch.tripped()) << rt::to_string(latch.reason());
  t.freeze(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_TRUE(latch.tripped());
  EXPECT_EQ(latch.reason(), rt::FaultReason::loop_stopped);
  t.freeze(false);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(latch.tripped());  // the loop runs again; leaving FAULT takes a command
  latch.clear();
  EXPECT_FALSE(latch.tripped());
  dog.stop();
  t.stop();
}

// The whole machine stalls 300 ms (a hypervisor's pause): this thread and the loop resume
// together, and the watchdog may look first. That silence is the machine's; from the watchdog's
// resumption the loop has its full limit again, and only silence past it trips.
TEST(Watchdog, SilenceWhileTheWholeMachineStalledIsNotALoopStopping) {
  rt::LoopStats s("loop", 1000);
  rt::FaultLatch latch;
  rt::WatchdogOptions w;  // 150 ms of silence (min_stall_s) and a check each 5 ms
  rt::Watchdog dog({&s}, latch, w);
  constexpr std::int64_t ms = 1'000'000;
  const std::int64_t t0 = rt::monotonic_ns();
  s.last_cycle_ns = t0;
  EXPECT_FALSE(dog.check(t0 + 1 * ms));
  EXPECT_FALSE(dog.check(t0 + 301 * ms));  // 300 ms late itself, and the loop silent since t0
  for (std::int64_t t = 306; t <= 451; t += 5) EXPECT_FALSE(dog.check(t0 + t * ms)) << t;
  EXPECT_TRUE(dog.check(t0 + 456 * ms));  // 155 ms of silence while the watchdog ran on time
  EXPECT_EQ(latch.reason(), rt::FaultReason::loop_stopped);
  // On a machine that did not stall, the same silence trips at its limit.
  rt::FaultLatch on_time;
  rt::Watchdog watched({&s}, on_time, w);
  s.last_cycle_ns = t0;
  std::int64_t t = 1;
  while (!watched.check(t0 + t * ms) && t < 1000) t += 5;
  EXPECT_EQ(t, 151);
  EXPECT_EQ(on_time.reason(), rt::FaultReason::loop_stopped);
}

TEST(Watchdog, TripsOnRepeatedOverruns) {
  rt::LoopStats quiet("baseline", 1000);  // a bare loop that missed nothing: the limit is absolute
  for (const rt::LoopStats* baseline : std::vector<const rt::LoopStats*>{nullptr, &quiet}) {
    rt::LoopStats s("late", 500);
    rt::FaultLatch latch;
    rt::WatchdogOptions w;
    w.max_overrun_events = 5;
    rt::Watchdog dog({&s}, latch, w, baseline);
    s.last_cycle_ns = rt::monotonic_ns();
    EXPECT_FALSE(dog.check(rt::monotonic_ns()));
    s.overrun_events = 6;
    EXPECT_TRUE(dog.check(rt::monotonic_ns()));
    EXPECT_EQ(latch.reason(), rt::FaultReason::overruns);
  }
}

TEST(Watchdog, OverrunsTheBareBaselineSeesTooAreTheMachinesNotTheLoops) {
  rt::LoopStats s("late", 500), bare("baseline", 1000);
  rt::FaultLatch latch;
  rt::WatchdogOptions w;
  w.max_overrun_events = 5;
  w.baseline_allowance = 2.0;
  rt::Watchdog dog({&s}, latch, w, &bare);
  s.last_cycle_ns = rt::monotonic_ns();
  EXPECT_FALSE(dog.check(rt::monotonic_ns()));  // opens the window
  bare.overrun_events = 10;  // the machine: 10 at 1 kHz, so 2 * 10 * 500/1000 = 10 more allowed
  s.overrun_events = 15;
  EXPECT_FALSE(dog.check(rt::monotonic_ns()));
  s.overrun_events = 16;
  EXPECT_TRUE(dog.check(rt::monotonic_ns()));
  EXPECT_EQ(latch.reason(), rt::FaultReason::overruns);
}

// Every part of fixture `v` carries v: its height (mm), its curve's estimated error (mm).
std::shared_ptr<const FixtureGeometry> fixture(int v) {
  return testing::flat_fixture(v, v, Eigen::VectorXd::Constant(2, v));
}

TEST(FixtureSlot, SwapsThousandsOfTimesUnderAReaderWithNoTornSnapshot) {
  FixtureSlot slot;
  slot.publish(fixture(1));
  std::atomic<bool> done{false};
  std::atomic<long> bad{0}, reads{0};
  std::atomic<std::uint64_t> allocations{0};
  std::thread reader([&] {
    int last = 0;
    while (!done.load()) {
      const std::uint64_t before = rt::cycle_counts().allocations;
      {
        rt::CycleScope cycle;
        const FixtureGeometry* f = slot.acquire(0);
        const int v = f->version;
        // Every part of one snapshot agrees with its version; versions never go back.
        if (f->curve_error_m[0] != v * 1e-3 || std::abs(f->curve(0, 2) - v * 1e-3) > 1e-12 ||
            std::abs(f->surface.mesh().vertices(0, 2) - v * 1e-3) > 1e-12 || v < last)
          ++bad;
        last = v;
        slot.release(0);
      }
      allocations += rt::cycle_counts().allocations - before;
      ++reads;
    }
  });
  for (int v = 2; v <= 3000; ++v) slot.publish(fixture(v));
  done = true;
  reader.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GT(reads.load(), 0);
  EXPECT_EQ(slot.swaps(), 3000u);
  EXPECT_EQ(slot.reclaim(), 1u);  // only the current one is left: no leak
  EXPECT_EQ(slot.current_shared()->version, 3000);
  if (rt::hooks_installed()) {
    EXPECT_EQ(allocations.load(), 0u);
  }
}

// Counts its live instances: the hand-over must free every object exactly once.
struct Counted {
  static inline std::atomic<int> live{0};
  int id;
  explicit Counted(int i) : id(i) { ++live; }
  ~Counted() { --live; }
};

TEST(Handoff, OffersOneAtATimeRetiresThePreviousAndFreesEachOnce) {
  {
    rt::Handoff<Counted> h;
    EXPECT_EQ(h.take(), nullptr);  // nothing offered
    EXPECT_TRUE(h.offer(std::make_unique<Counted>(1)));
    EXPECT_FALSE(h.offer(std::make_unique<Counted>(2)));  // the first is not taken yet: refused
    EXPECT_EQ(Counted::live.load(), 1);                   // and the refused one freed
    Counted* a = h.take();
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->id, 1);
    EXPECT_EQ(h.active(), a);
    EXPECT_FALSE(h.pending());
    EXPECT_TRUE(h.offer(std::make_unique<Counted>(3)));
    EXPECT_EQ(h.take()->id, 3);  // 1 retired, still alive until reclaimed
    EXPECT_EQ(Counted::live.load(), 2);
    EXPECT_TRUE(h.offer(std::make_unique<Counted>(4)));  // offer reclaims 1 first
    EXPECT_EQ(Counted::live.load(), 2);
    EXPECT_EQ(h.take()->id, 4);
    h.reclaim();  // 3 freed: only the active one is left
    EXPECT_EQ(Counted::live.load(), 1);
    EXPECT_TRUE(h.offer(std::make_unique<Counted>(5)));
  }
  EXPECT_EQ(Counted::live.load(), 0);  // the destructor freed the active and the retired one
}

TEST(Handoff, ThousandsOfOffersUnderARealTimeTakerAllocateNothingInItsCycles) {
  rt::Handoff<Counted> h;
  std::atomic<bool> done{false};
  std::atomic<long> taken{0}, out_of_order{0};
  std::atomic<std::uint64_t> allocations{0};
  std::thread taker([&] {
    int last = 0;
    while (!done.load()) {
      const std::uint64_t before = rt::cycle_counts().allocations;
      {
        rt::CycleScope cycle;
        if (Counted* c = h.take()) {
          if (c->id <= last) ++out_of_order;
          last = c->id;
          ++taken;
        }
      }
      allocations += rt::cycle_counts().allocations - before;
    }
  });
  int offered = 0;
  for (int i = 1; offered < 2000; ++i) {
    if (h.offer(std::make_unique<Counted>(i))) ++offered;
    std::this_thread::yield();
  }
  while (h.pending()) {  // the last one taken too
    h.reclaim();
    std::this_thread::yield();
  }
  done = true;
  taker.join();
  EXPECT_EQ(taken.load(), 2000);
  EXPECT_EQ(out_of_order.load(), 0);
  h.reclaim();
  EXPECT_EQ(Counted::live.load(), 1);  // the active one only: none leaked
  if (rt::hooks_installed()) {
    EXPECT_EQ(allocations.load(), 0u);
  }
}

TEST(CycleHooks, CountAnAllocationInsideACycleAndNoneOutside) {
  if (!rt::hooks_installed()) GTEST_SKIP() << "sanitizer build: the counters are off";
  const auto before = rt::cycle_counts();
  static int* volatile outside;
  outside = new int(1);
  delete outside;
  EXPECT_EQ(rt::cycle_counts().allocations, before.allocations);
  {
    rt::CycleScope cycle;
    static int* volatile sink;  // a new/delete pair the compiler may not elide
    sink = new int(2);
    delete sink;
    pthread_mutex_t m = PTHREAD_MUTEX_INITIALIZER;
    pthread_mutex_lock(&m);
    pthread_mutex_unlock(&m);
  }
  EXPECT_EQ(rt::cycle_counts().allocations, before.allocations + 1);
  EXPECT_EQ(rt::cycle_counts().locks, before.locks + 1);
}

}  // namespace
}  // namespace vfreg::robot
