#pragma once
// Aligns one group's per-channel samples into epochs (service side, pure: arrival times are
// passed in). A bounded buffer, a timeout for incomplete epochs, validation of every sample,
// and channel staleness. Nothing here blocks: a missing channel becomes stale, never a wait.
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "fdi/model/reject_categories.hpp"

namespace fdi {

/// What became of one sample: accepted, or rejected in one of FDI_SAMPLE_REJECT_CATEGORIES
/// (fdi/model/reject_categories.hpp says what each means); to_string gives each its name.
#define FDI_VERDICT_ENUMERATOR(name) name,
enum class SampleVerdict : std::uint8_t { accepted, FDI_SAMPLE_REJECT_CATEGORIES(FDI_VERDICT_ENUMERATOR) };
#undef FDI_VERDICT_ENUMERATOR
const char* to_string(SampleVerdict v);
/// Every reject verdict, in FDI_SAMPLE_REJECT_CATEGORIES's order.
#define FDI_REJECT_VERDICT(name) SampleVerdict::name,
inline constexpr SampleVerdict kRejectVerdicts[] = {FDI_SAMPLE_REJECT_CATEGORIES(FDI_REJECT_VERDICT)};
#undef FDI_REJECT_VERDICT

struct AlignerConfig {
  int buffer_epochs = 64;                  // epochs held at most; the oldest is forced out beyond
  std::int64_t timeout_ns = 50'000'000;    // an incomplete epoch is processed after waiting this long
  std::int64_t stale_ns = 200'000'000;     // a channel with no valid sample for this long is stale
  std::int64_t max_ahead_epochs = 100000;  // epochs further ahead of the stream are rejected
  std::int64_t conflict_hold_ns = 1'000'000'000;  // reason::conflicting_sources stays this long after the last conflict
};

struct AlignedEpoch {
  std::uint64_t epoch = 0;
  std::vector<double> values;          // per channel (unset where absent)
  std::vector<std::uint8_t> present;   // per channel: a valid sample arrived
  std::int64_t newest_timestamp_ns = 0;  // newest writer timestamp among the samples
  bool complete = false;               // every live channel was present
  bool resynced = false;               // first epoch after the stream restarted (filters restart)
};

class EpochAligner {
 public:
  /// range_per_channel: saturation range of each channel (|value| above it is rejected).
  EpochAligner(std::vector<double> range_per_channel, AlignerConfig config);

  int channels() const { return static_cast<int>(range_.size()); }
  /// Validates and buffers one sample; arrival_ns is the receiver's clock.
  SampleVerdict push(int channel, std::uint64_t epoch, double value, std::int64_t timestamp_ns,
                     std::int64_t arrival_ns);
  /// The next epoch ready for processing, in increasing epoch order: complete (every live
  /// channel present), or waited past the timeout, or forced out by a full buffer.
  bool pop(AlignedEpoch& out, std::int64_t now_ns);
  /// Marks a channel stale now (a DDS deadline missed or a writer lost); a new sample clears it.
  void mark_stale(int channel, std::int64_t now_ns);
  /// Whether channel c is stale at now_ns (timeout since its last valid sample, or marked).
  bool stale(int channel, std::int64_t now_ns) const;
  bool all_stale(std::int64_t now_ns) const;
  std::uint64_t last_epoch(int channel) const { return chan_[static_cast<std::size_t>(channel)].last_epoch; }
  std::int64_t last_arrival_ns(int channel) const { return chan_[static_cast<std::size_t>(channel)].last_arrival_ns; }
  const AlignerConfig& config() const { return cfg_; }
  bool has_data(int channel) const { return chan_[static_cast<std::size_t>(channel)].seen; }
  std::uint64_t next_epoch() const { return next_epoch_; }
  std::size_t buffered() const { return slots_.size(); }

 private:
  struct Slot {
    std::vector<double> values;
    std::vector<std::uint8_t> present;
    std::vector<std::uint8_t> settled;  // present or rejected: nothing more to wait for
    std::int64_t first_arrival_ns = 0;
    std::int64_t newest_timestamp_ns = 0;
  };
  struct Channel {
    bool seen = false;
    std::uint64_t last_epoch = 0;
    std::int64_t last_arrival_ns = 0;
    bool marked_stale = false;
  };
  Slot& slot_for(std::uint64_t epoch, std::int64_t arrival_ns);
  bool complete(const Slot& s, std::int64_t now_ns) const;

  std::vector<double> range_;
  AlignerConfig cfg_;
  std::map<std::uint64_t, Slot> slots_;
  std::vector<Channel> chan_;
  bool started_ = false;           // an epoch has been processed
  std::uint64_t next_epoch_ = 0;   // epochs below this were processed
  bool resync_pending_ = false;
  bool stream_started_ = false;    // a sample arrived since construction or the last resync
  std::int64_t stream_start_ns_ = 0;
};

}  // namespace fdi
