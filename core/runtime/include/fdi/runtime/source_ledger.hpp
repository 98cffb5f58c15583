#pragma once
// Which source delivered which value for each channel's recent epochs, so that a second
// writer of a channel is noticed even without DDS Security: a sample for an epoch already
// received, from another source, with another value, conflicts. Pure: a source is an opaque
// id the transport gives (0: unknown, never compared).
#include <cstdint>
#include <vector>

namespace fdi {

class SourceLedger {
 public:
  /// depth_epochs: how many recent epochs are remembered per channel (a ring; older ones are
  /// forgotten, and a late sample for one of them cannot be compared).
  SourceLedger(int channels, int depth_epochs);

  /// The accepted sample of (channel, epoch): its value and source.
  void record(int channel, std::uint64_t epoch, double value, std::uint64_t source);
  /// Whether a further sample of (channel, epoch) conflicts with the recorded one: both
  /// sources known and different, values different bit for bit. On true, first_value is the
  /// recorded value.
  bool conflicts(int channel, std::uint64_t epoch, double value, std::uint64_t source, double& first_value) const;

 private:
  struct Entry {
    bool used = false;
    std::uint64_t epoch = 0;
    double value = 0.0;
    std::uint64_t source = 0;
  };
  const Entry* find(int channel, std::uint64_t epoch) const;
  std::size_t depth_;
  int channels_;
  std::vector<Entry> ring_;  // [channel * depth + epoch % depth]
};

}  // namespace fdi
