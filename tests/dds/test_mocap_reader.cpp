// The mocap RT thread's reader over real DDS: WaitSet wake-up on a pose, timeout, wake(),
// rejection through the processor, a pose from lfc-topic in another process, and the heap on
// the take path (counted with a replaced operator new, per thread).
#include "lfc/common/clock.hpp"
#include "lfc/dds/config.hpp"
#include "lfc/dds/conversions.hpp"
#include "lfc/dds/mocap_reader.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>

// Every heap allocation goes through malloc (operator new included). This executable counts
// the calls made on a thread while t_counting is set by replacing malloc/calloc/realloc and
// forwarding to glibc (not in ASan builds, whose allocator is ASan's).
namespace {
thread_local bool t_counting = false;
thread_local std::uint64_t t_allocations = 0;
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// ASan owns malloc: no counting in sanitizer builds (kHeapCounted below); the default build counts.
constexpr bool kHeapCounted = false;
#else
constexpr bool kHeapCounted = true;
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  if (t_counting) ++t_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t m) {
  if (t_counting) ++t_allocations;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (t_counting) ++t_allocations;
  return __libc_realloc(p, n);
}
#endif

namespace lfc::dds {
namespace {

using test::Child;
using test::test_domain;

constexpr std::int64_t kMs = 1'000'000;

struct Fixture : ::testing::Test {
  Participant p{test_domain(), default_qos_file()};
  mocap::MocapConfig cfg;
};

TEST_F(Fixture, WakesOnAPoseAndKeepsItsCaptureStamp) {
  MocapReader reader(p, "rt/lfc_test/body/pose", cfg);
  Writer<geometry_msgs::msg::PoseStampedPubSubType> w(p, "rt/lfc_test/body/pose", QosClass::Stream);
  ASSERT_TRUE(w.wait_for_readers(1, 5000));
  geometry_msgs::msg::PoseStamped m;
  const std::int64_t capture = lfc::realtime_now_ns() - 3 * kMs;
  to_msg(Eigen::Vector3d(0.5, -0.25, 1.0), Eigen::Quaterniond::Identity(), capture, "world", m);
  ASSERT_TRUE(w.write(m));
  MocapState s;
  const auto r = reader.wait_and_take(2000 * kMs, s);
  ASSERT_EQ(r.status, MocapReader::Status::Sample);
  EXPECT_EQ(r.taken, 1);
  EXPECT_EQ(s.sent_realtime_ns, capture);
  EXPECT_EQ(eig(s.measured_pos_W_m), Eigen::Vector3d(0.5, -0.25, 1.0));
  EXPECT_GT(s.age_s, 0.003);
  EXPECT_LT(s.age_s, 0.5);
  EXPECT_EQ(reader.processor().counters().accepted.load(), 1u);
}

TEST_F(Fixture, TimesOutWithoutDataAndReturnsWokenOnWake) {
  MocapReader reader(p, "rt/lfc_test/quiet/pose", cfg);
  MocapState s;
  const std::int64_t t0 = lfc::mono_now_ns();
  EXPECT_EQ(reader.wait_and_take(50 * kMs, s).status, MocapReader::Status::Timeout);
  EXPECT_GE(lfc::mono_now_ns() - t0, 45 * kMs);
  std::thread waker([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    reader.wake();
  });
  EXPECT_EQ(reader.wait_and_take(5000 * kMs, s).status, MocapReader::Status::Woken);
  waker.join();
}

TEST_F(Fixture, NanPoseIsRejectedAndCounted) {
  MocapReader reader(p, "rt/lfc_test/nan/pose", cfg);
  Writer<geometry_msgs::msg::PoseStampedPubSubType> w(p, "rt/lfc_test/nan/pose", QosClass::Stream);
  ASSERT_TRUE(w.wait_for_readers(1, 5000));
  geometry_msgs::msg::PoseStamped m;
  to_msg(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 1), Eigen::Quaterniond::Identity(),
         lfc::realtime_now_ns(), "world", m);
  ASSERT_TRUE(w.write(m));
  MocapState s;
  const auto r = reader.wait_and_take(2000 * kMs, s);
  EXPECT_EQ(r.status, MocapReader::Status::Rejected);
  EXPECT_EQ(r.verdict, mocap::MocapVerdict::Nan);
  EXPECT_EQ(reader.processor().counters().rejected_nan.load(), 1u);
}

TEST_F(Fixture, PosesFromAnotherProcessArriveAtTheirRateWithoutHeapUseOnTheTakePath) {
  // GIVEN lfc-topic publishing a test pose at 100 Hz from another process
  MocapReader reader(p, "rt/lfc_test/remote/pose", cfg);
  Child pub({LFC_TOPIC_BIN, "--domain", std::to_string(test_domain()), "pub", "rt/lfc_test/remote/pose", "--pose",
             "1", "2", "0.5", "--rate", "100", "--count", "3000"});
  MocapState s;
  int samples = 0;
  // Warm-up: discovery and the first samples may allocate (history, string capacity).
  for (int i = 0; i < 500 && samples < 30; ++i) {
    if (reader.wait_and_take(100 * kMs, s).status == MocapReader::Status::Sample) ++samples;
  }
  ASSERT_EQ(samples, 30) << "no poses from the lfc-topic process";
  // The counter itself sees an allocation (so a zero below means something).
  t_allocations = 0;
  t_counting = true;
  void* (*volatile alloc)(std::size_t) = std::malloc;  // volatile: the call cannot be elided
  void* probe = alloc(100);
  t_counting = false;
  std::free(probe);
  if (kHeapCounted) {
    ASSERT_GE(t_allocations, 1u);
  }
  // WHEN the RT loop runs for 200 more samples
  t_allocations = 0;
  t_counting = true;
  int more = 0;
  for (int i = 0; i < 2000 && more < 200; ++i) {
    if (reader.wait_and_take(100 * kMs, s).status == MocapReader::Status::Sample) ++more;
  }
  t_counting = false;
  // THEN none of them allocated on this thread, and the rate monitor sees ~100 Hz
  ASSERT_EQ(more, 200);
  if (kHeapCounted) {
    EXPECT_EQ(t_allocations, 0u) << "heap allocations on the mocap thread's wait/take path";
  }
  EXPECT_EQ(eig(s.measured_pos_W_m), Eigen::Vector3d(1, 2, 0.5));
  const auto st = reader.processor().status(lfc::mono_now_ns());
  EXPECT_GT(st.rate_hz, 60.0);
  EXPECT_LT(st.rate_hz, 140.0);
  std::printf("rate %.1f Hz, latency %.3f ms, accepted %llu of %llu\n", st.rate_hz, st.latency_ms,
              static_cast<unsigned long long>(st.accepted), static_cast<unsigned long long>(st.received));
}

}  // namespace
}  // namespace lfc::dds
