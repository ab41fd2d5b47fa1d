#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <thread>

#include "lfc/rt/spsc_queue.hpp"
#include "stress_scale.hpp"

using lfc::rt::SpscQueue;
using lfc::rt::test::scaled;

namespace {

using Payload = lfc::rt::test::Checked<3>;

static_assert(!std::is_copy_constructible_v<SpscQueue<int, 4>>);
static_assert(!std::is_move_constructible_v<SpscQueue<int, 4>>);
static_assert(noexcept(std::declval<SpscQueue<int, 4>&>().try_push(1)));
static_assert(noexcept(std::declval<SpscQueue<int, 4>&>().front()));
static_assert(noexcept(std::declval<SpscQueue<int, 4>&>().pop()));
static_assert(noexcept(std::declval<SpscQueue<int, 4>&>().try_claim()));
static_assert(noexcept(std::declval<SpscQueue<int, 4>&>().commit()));
static_assert(SpscQueue<int, 8>::capacity() == 8);

}  // namespace

TEST(SpscQueue, FifoOrderAndEmpty) {
  SpscQueue<int, 8> q;
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.front(), nullptr);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_EQ(q.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    int v = -1;
    ASSERT_TRUE(q.try_pop(v));
    EXPECT_EQ(v, i);
  }
  int v = -1;
  EXPECT_FALSE(q.try_pop(v));
  EXPECT_EQ(v, -1);
}

TEST(SpscQueue, FullQueueRefusesAndCountsTheDrop) {
  SpscQueue<int, 4> q;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99));
  EXPECT_FALSE(q.try_push(100));
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(q.pushed(), 4u);
  ASSERT_NE(q.front(), nullptr);
  EXPECT_EQ(*q.front(), 0);  // the refused values never overwrote the oldest
  q.pop();
  EXPECT_TRUE(q.try_push(4));
  int v = 0;
  for (int expect = 1; expect <= 4; ++expect) {
    ASSERT_TRUE(q.try_pop(v));
    EXPECT_EQ(v, expect);
  }
}

TEST(SpscQueue, ClaimFillsASlotInPlaceAndOnlyACommitPublishesIt) {
  SpscQueue<std::array<int, 4>, 4> q;
  std::array<int, 4>* slot = q.try_claim();
  ASSERT_NE(slot, nullptr);
  (*slot)[0] = 7;
  EXPECT_TRUE(q.empty());  // claimed, not committed: the consumer sees nothing
  EXPECT_EQ(q.try_claim(), slot);  // an abandoned claim is claimed again
  (*slot)[0] = 8;
  q.commit();
  ASSERT_NE(q.front(), nullptr);
  EXPECT_EQ(q.front(), slot);  // read where it was written: no copy
  EXPECT_EQ((*q.front())[0], 8);
  q.pop();
  // Full: no slot, and the refusal is counted as try_push counts it.
  for (int i = 0; i < 4; ++i) {
    std::array<int, 4>* s = q.try_claim();
    ASSERT_NE(s, nullptr);
    (*s)[0] = 10 + i;
    q.commit();
  }
  EXPECT_EQ(q.try_claim(), nullptr);
  EXPECT_EQ(q.dropped(), 1u);
  EXPECT_FALSE(q.try_push({}));
  EXPECT_EQ(q.dropped(), 2u);
  for (int i = 0; i < 4; ++i) {
    std::array<int, 4> v{};
    ASSERT_TRUE(q.try_pop(v));
    EXPECT_EQ(v[0], 10 + i);
  }
  EXPECT_EQ(q.pushed(), 5u);
}

TEST(SpscQueue, WrapsAroundManyTimes) {
  SpscQueue<std::uint64_t, 4> q;
  std::uint64_t next_out = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    ASSERT_TRUE(q.try_push(i));
    if (i % 3 == 2) {
      std::uint64_t v = 0;
      while (q.try_pop(v)) EXPECT_EQ(v, next_out++);
    }
  }
  std::uint64_t v = 0;
  while (q.try_pop(v)) EXPECT_EQ(v, next_out++);
  EXPECT_EQ(next_out, 1000u);
}

// Two threads, millions of checksummed payloads through a small queue (so it is often full and
// often empty): every payload arrives exactly once, in order, intact.
TEST(SpscQueue, TwoThreadStressNoLossDuplicationOrReordering) {
  const std::uint64_t n = scaled(3'000'000);
  auto q = std::make_unique<SpscQueue<Payload, 64>>();
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < n; ++i) {
      const Payload p = Payload::make(i);
      while (!q->try_push(p)) std::this_thread::yield();
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t corrupt = 0;
  std::uint64_t out_of_order = 0;
  Payload p;
  while (expected < n) {
    if (!q->try_pop(p)) {
      std::this_thread::yield();
      continue;
    }
    if (!p.whole()) ++corrupt;
    if (p.seq != expected) ++out_of_order;
    expected = p.seq + 1;
  }
  producer.join();
  EXPECT_EQ(corrupt, 0u);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(expected, n);
  EXPECT_TRUE(q->empty());
  EXPECT_EQ(q->pushed(), n);
  EXPECT_GT(q->dropped(), 0u) << "the producer never found the queue full: the test did not stress it";
}
