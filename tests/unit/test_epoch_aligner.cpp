#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "fdi/runtime/epoch_aligner.hpp"

using namespace fdi;

namespace {
constexpr std::int64_t ms = 1'000'000;
AlignerConfig cfg() {
  AlignerConfig c;
  c.buffer_epochs = 8;
  c.timeout_ns = 50 * ms;
  c.stale_ns = 200 * ms;
  c.max_ahead_epochs = 1000;
  return c;
}
}  // namespace

TEST_CASE("complete epochs come out in epoch order whatever the arrival order", "[aligner]") {
  EpochAligner a({10.0, 10.0, 10.0}, cfg());
  std::int64_t t = 1000 * ms;
  // epoch 1 arrives before epoch 0 is complete
  REQUIRE(a.push(0, 0, 0.1, 1, t) == SampleVerdict::accepted);
  REQUIRE(a.push(0, 1, 0.2, 2, t) == SampleVerdict::accepted);
  REQUIRE(a.push(1, 1, 0.2, 2, t) == SampleVerdict::accepted);
  REQUIRE(a.push(2, 1, 0.2, 2, t) == SampleVerdict::accepted);
  AlignedEpoch e;
  CHECK_FALSE(a.pop(e, t));  // epoch 0 still waits for channels 1 and 2
  REQUIRE(a.push(2, 0, 0.3, 3, t) == SampleVerdict::accepted);
  REQUIRE(a.push(1, 0, 0.4, 1, t) == SampleVerdict::accepted);
  REQUIRE(a.pop(e, t));
  CHECK(e.epoch == 0);
  CHECK(e.complete);
  CHECK(e.values[1] == 0.4);
  CHECK(e.newest_timestamp_ns == 3);
  REQUIRE(a.pop(e, t));
  CHECK(e.epoch == 1);
  CHECK_FALSE(a.pop(e, t));
}

TEST_CASE("every kind of bad sample gets its own verdict and settles its slot", "[aligner]") {
  EpochAligner a({10.0, 10.0, 10.0}, cfg());
  const std::int64_t t = 1000 * ms;
  CHECK(a.push(0, 5, std::numeric_limits<double>::quiet_NaN(), 0, t) == SampleVerdict::nan);
  CHECK(a.push(1, 5, -std::numeric_limits<double>::infinity(), 0, t) == SampleVerdict::inf);
  CHECK(a.push(2, 5, 10.5, 0, t) == SampleVerdict::out_of_range);
  CHECK(a.push(3, 5, 0.0, 0, t) == SampleVerdict::unknown_channel);
  CHECK(a.push(-1, 5, 0.0, 0, t) == SampleVerdict::unknown_channel);
  // every channel of epoch 5 was rejected: nothing to wait for, it goes out at once, empty
  AlignedEpoch e;
  REQUIRE(a.pop(e, t));
  CHECK(e.epoch == 5);
  CHECK_FALSE(e.complete);
  CHECK(e.present == std::vector<std::uint8_t>{0, 0, 0});
  CHECK(a.push(0, 6, 1.0, 0, t) == SampleVerdict::accepted);
  CHECK(a.push(0, 6, 1.0, 0, t) == SampleVerdict::duplicate);       // still buffered
  CHECK(a.push(0, 6, 9.0e9, 0, t) == SampleVerdict::duplicate);     // repeats a received epoch
  CHECK(a.push(1, 6, 10.0, 0, t) == SampleVerdict::accepted);       // at the range is valid
  CHECK(a.push(2, 6, -1.0, 0, t) == SampleVerdict::accepted);
  REQUIRE(a.pop(e, t));
  CHECK(e.epoch == 6);
  CHECK(a.push(0, 6, 1.0, 0, t) == SampleVerdict::duplicate);       // already processed, same epoch
  CHECK(a.push(1, 3, 1.0, 0, t) == SampleVerdict::out_of_order);    // older than processed
  CHECK(a.push(1, 7 + 1001, 1.0, 0, t) == SampleVerdict::out_of_order);  // implausibly far ahead
  CHECK(a.push(1, 7 + 1000, 1.0, 0, t) == SampleVerdict::accepted);
}

TEST_CASE("an incomplete epoch waits for the timeout, then goes out without the missing channel", "[aligner]") {
  EpochAligner a({10.0, 10.0}, cfg());
  const std::int64_t t = 1000 * ms;
  a.push(0, 0, 1.0, 0, t);
  a.push(1, 0, 1.0, 0, t);
  AlignedEpoch e;
  REQUIRE(a.pop(e, t));
  a.push(0, 1, 1.0, 0, t + 10 * ms);
  CHECK_FALSE(a.pop(e, t + 59 * ms));
  REQUIRE(a.pop(e, t + 60 * ms));
  CHECK(e.epoch == 1);
  CHECK_FALSE(e.complete);
  CHECK(e.present == std::vector<std::uint8_t>{1, 0});
}

TEST_CASE("a full buffer forces the oldest epoch out", "[aligner]") {
  EpochAligner a({10.0, 10.0}, cfg());
  const std::int64_t t = 1000 * ms;
  a.push(0, 0, 1.0, 0, t);
  a.push(1, 0, 1.0, 0, t);
  AlignedEpoch e;
  REQUIRE(a.pop(e, t));
  for (std::uint64_t k = 1; k <= 8; ++k) a.push(0, k, 1.0, 0, t);
  CHECK_FALSE(a.pop(e, t));  // 8 buffered: within the bound
  a.push(0, 9, 1.0, 0, t);
  REQUIRE(a.pop(e, t));
  CHECK(e.epoch == 1);
  CHECK(a.buffered() == 8);
}

TEST_CASE("a silent channel becomes stale and is no longer waited for; a new sample revives it", "[aligner]") {
  EpochAligner a({10.0, 10.0, 10.0}, cfg());
  std::int64_t t = 1000 * ms;
  for (int c = 0; c < 3; ++c) a.push(c, 0, 1.0, 0, t);
  AlignedEpoch e;
  REQUIRE(a.pop(e, t));
  // channel 2 goes silent; 0 and 1 go on at 100 Hz
  std::uint64_t k = 1;
  for (; k <= 30; ++k) {
    t += 10 * ms;
    a.push(0, k, 1.0, 0, t);
    a.push(1, k, 1.0, 0, t);
    while (a.pop(e, t)) {
    }
  }
  CHECK(a.stale(2, t));
  CHECK_FALSE(a.stale(0, t));
  a.push(0, k, 1.0, 0, t);
  a.push(1, k, 1.0, 0, t);
  REQUIRE(a.pop(e, t));  // at once: not waiting for the stale channel
  CHECK(e.epoch == k);
  CHECK(e.present == std::vector<std::uint8_t>{1, 1, 0});
  ++k;
  a.push(2, k, 1.0, 0, t);
  CHECK_FALSE(a.stale(2, t));
  a.mark_stale(1, t);  // a DDS deadline missed
  CHECK(a.stale(1, t));
  a.push(1, k, 1.0, 0, t);
  CHECK_FALSE(a.stale(1, t));
}

TEST_CASE("after every channel went stale, a restarted stream is accepted from epoch 0", "[aligner]") {
  EpochAligner a({10.0, 10.0}, cfg());
  std::int64_t t = 1000 * ms;
  AlignedEpoch e;
  for (std::uint64_t k = 0; k < 100; ++k) {
    a.push(0, k, 1.0, 0, t);
    a.push(1, k, 1.0, 0, t);
    REQUIRE(a.pop(e, t));
    CHECK_FALSE(e.resynced);
  }
  CHECK(a.push(0, 3, 1.0, 0, t) == SampleVerdict::out_of_order);  // alive: an old epoch is rejected
  t += 300 * ms;
  CHECK(a.all_stale(t));
  CHECK(a.push(0, 0, 1.0, 0, t) == SampleVerdict::accepted);
  CHECK(a.push(1, 0, 1.0, 0, t) == SampleVerdict::accepted);
  REQUIRE(a.pop(e, t));
  CHECK(e.epoch == 0);
  CHECK(e.resynced);
}

TEST_CASE("channels that start late are waited for during the first stale period only", "[aligner]") {
  EpochAligner a({10.0, 10.0}, cfg());
  const std::int64_t t = 1000 * ms;
  a.push(0, 0, 1.0, 0, t);
  AlignedEpoch e;
  CHECK_FALSE(a.pop(e, t + 10 * ms));  // channel 1 never seen: waited for
  a.push(1, 0, 1.0, 0, t + 20 * ms);
  REQUIRE(a.pop(e, t + 20 * ms));
  CHECK(e.complete);
}
