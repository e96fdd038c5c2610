// rt/: the periodic loop's accounting on a virtual clock (lateness, misses, skip-ahead), the
// histograms, the SPSC ring across threads, sd_notify's datagrams, and RT set-up's warnings.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <thread>

#include "rt/latency_histogram.h"
#include "rt/periodic_loop.h"
#include "rt/rt_setup.h"
#include "rt/spsc_ring.h"
#include "rt/systemd_notify.h"
#include "tests/unit/test_data.h"

namespace rgbt::rt {
namespace {

constexpr std::int64_t ms = 1'000'000;

TEST(PeriodicLoop, WakesOnAbsoluteDeadlines) {
  VirtualClock clock(1000 * ms);
  LoopRegistry figures;
  PeriodicLoop loop(clock, 10 * ms, 10 * ms, figures, clock);
  for (int k = 1; k <= 5; ++k) {
    const CycleStart start = loop.wait();
    EXPECT_EQ(start.deadline_ns, 1000 * ms + k * 10 * ms);
    EXPECT_EQ(start.lateness_ns, 0);
    clock.advance_ns(3 * ms);  // the work
    loop.done();
  }
  EXPECT_EQ(loop.misses(), 0u);
  EXPECT_EQ(figures.figure(LoopFigure::compute).percentile_us(0.5), 3000.0);
  EXPECT_EQ(figures.count(LoopCount::cycles), 5u);
}

TEST(PeriodicLoop, CountsMissesAndSkipsAheadInsteadOfBursting) {
  VirtualClock clock(0);
  LoopRegistry figures;
  PeriodicLoop loop(clock, 10 * ms, 10 * ms, figures, clock);
  loop.wait();                // deadline 10 ms
  clock.advance_ns(25 * ms);  // overran the deadlines at 20 and 30 ms
  loop.done();
  const CycleStart late = loop.wait();
  EXPECT_EQ(late.skipped, 2u);
  EXPECT_EQ(late.deadline_ns, 40 * ms);  // the first deadline still ahead, not 20 ms
  EXPECT_EQ(late.cycle, 4u);
  EXPECT_EQ(loop.misses(), 2u);
  EXPECT_EQ(loop.miss_streak(), 1u);
  loop.done();
  const CycleStart next = loop.wait();
  EXPECT_EQ(next.deadline_ns, 50 * ms);
  EXPECT_EQ(loop.miss_streak(), 0u);
}

TEST(PeriodicLoop, CountsNoLatenessForTheSetUpBeforeTheFirstCycle) {
  VirtualClock clock(0);
  LoopRegistry figures;
  PeriodicLoop loop(clock, 10 * ms, 4 * ms, figures, clock);
  clock.advance_ns(70 * ms);  // locking memory, starting the capture threads
  const CycleStart first = loop.wait();
  EXPECT_EQ(first.deadline_ns, 74 * ms);
  EXPECT_EQ(first.lateness_ns, 0);
  loop.done();
  EXPECT_EQ(loop.wait().deadline_ns, 84 * ms);
  EXPECT_EQ(loop.misses(), 0u);
}

// A virtual clock whose sleeps overrun by a fixed time, as a loaded kernel's do.
class OversleepingClock final : public Clock {
 public:
  std::int64_t now_ns() const override { return time_.now_ns(); }
  void sleep_until_ns(std::int64_t at_ns) override { time_.sleep_until_ns(at_ns + 300'000); }

 private:
  VirtualClock time_;
};

TEST(PeriodicLoop, MeasuresWakeUpLateness) {
  OversleepingClock clock;
  LoopRegistry figures;
  PeriodicLoop loop(clock, 10 * ms, 10 * ms, figures, clock);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(loop.wait().lateness_ns, 300'000);
    loop.done();
  }
  EXPECT_EQ(figures.figure(LoopFigure::lateness).max_ns(), 300'000);
  EXPECT_EQ(loop.misses(), 0u);
}

TEST(LatencyHistogram, QuotesPercentilesFromItsBuckets) {
  LatencyHistogram h;
  for (int k = 1; k <= 100; ++k) h.add(k * 100'000);  // 0.1 … 10 ms
  EXPECT_NEAR(h.percentile_us(0.5), 5000.0, 10.0);
  EXPECT_NEAR(h.percentile_us(0.99), 9900.0, 10.0);
  EXPECT_EQ(h.percentile_us(1.0), 10'000.0);
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(LatencyHistogram().percentile_us(0.5), 0.0);
}

// Every figure the rig reports ranks its samples one way: nearest rank, the smallest sample that
// a share p of them do not exceed (an interpolating or floor((n-1)p) rank gives 3 ms here).
TEST(LatencyHistogram, RanksByNearestRank) {
  EXPECT_EQ(nearest_rank(0.9, 4), 4u);
  EXPECT_EQ(nearest_rank(0.5, 4), 2u);
  EXPECT_EQ(nearest_rank(0.0, 5), 1u);
  EXPECT_EQ(nearest_rank(1.0, 5), 5u);
  EXPECT_EQ(nearest_rank(0.5, 0), 1u);
  LatencyHistogram h;
  for (int k = 1; k <= 4; ++k) h.add(k * ms);
  EXPECT_EQ(h.percentile_us(0.9), 4000.0);
  EXPECT_EQ(h.percentile_us(0.5), 2010.0);  // the upper edge of 2 ms's 10-µs bucket
}

// A reader's window: what was added since an earlier reading, ranked on its own.
TEST(LatencyHistogram, SinceAnEarlierReadingHoldsOnlyTheLaterSamples) {
  LatencyHistogram h;
  for (int k = 0; k < 100; ++k) h.add(1 * ms);
  const HistogramCounts before = h.read();
  for (int k = 0; k < 10; ++k) h.add(5 * ms);
  const HistogramCounts window = h.read().since(before);
  EXPECT_EQ(window.count, 10u);
  EXPECT_NEAR(window.percentile_us(0.5), 5000.0, 10.0);
  EXPECT_NEAR(h.percentile_us(0.5), 1000.0, 10.0);
}

TEST(SpscRing, HandsOverEveryValueInOrderAcrossThreads) {
  SpscRing<std::uint32_t, 64> ring;
  constexpr std::uint32_t total = 200'000;
  std::thread producer([&] {
    for (std::uint32_t v = 0; v < total;)
      if (ring.push(v)) ++v;
  });
  std::uint32_t expected = 0;
  std::uint32_t value = 0;
  while (expected < total) {
    if (!ring.pop(value)) continue;
    ASSERT_EQ(value, expected);
    ++expected;
  }
  producer.join();
  EXPECT_EQ(ring.size(), 0u);
}

TEST(SpscRing, RefusesWhenFull) {
  SpscRing<int, 4> ring;
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(ring.push(k));
  EXPECT_FALSE(ring.push(9));
  int v = 0;
  EXPECT_TRUE(ring.pop(v));
  EXPECT_EQ(v, 0);
  EXPECT_TRUE(ring.push(9));
}

TEST(SystemdNotifier, SendsReadyAndPingsAtHalfTheWatchdogInterval) {
  const std::string path = (test::scratch_folder() / "notify.sock").string();
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  path.copy(address.sun_path, sizeof address.sun_path - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "2000000", 1);
  SystemdNotifier notifier;
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ASSERT_TRUE(notifier.active());
  notifier.ready();
  notifier.keep_alive(5'000'000'000);
  notifier.keep_alive(5'500'000'000);  // under a second since the last ping: nothing
  notifier.keep_alive(6'000'000'000);
  std::vector<std::string> got;
  char buffer[64];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT)) > 0;)
    got.emplace_back(buffer, static_cast<std::size_t>(n));
  ::close(fd);
  EXPECT_EQ(got, (std::vector<std::string>{"READY=1", "WATCHDOG=1", "WATCHDOG=1"}));
}

TEST(RtSetup, AppliesWhatItMayAndWarnsOfTheRest) {
  EXPECT_TRUE(apply_rt({}).empty());
  RtRequest request;
  request.fifo_priority = 1;
  request.prefault_stack_bytes = 64 * 1024;
  const std::vector<std::string> warnings = apply_rt(request);
  int policy = 0;
  sched_param param{};
  pthread_getschedparam(pthread_self(), &policy, &param);
  if (warnings.empty()) {
    EXPECT_EQ(policy, SCHED_FIFO);
    param.sched_priority = 0;
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  } else {
    EXPECT_NE(warnings.front().find("LimitRTPRIO"), std::string::npos) << warnings.front();
  }
}

}  // namespace
}  // namespace rgbt::rt
