#include "fdi/runtime/source_ledger.hpp"

#include <cstring>

#include "fdi/model/error.hpp"

namespace fdi {

SourceLedger::SourceLedger(int channels, int depth_epochs)
    : depth_(depth_epochs > 0 ? static_cast<std::size_t>(depth_epochs) : 0U), channels_(channels) {
  if (channels < 0 || depth_epochs < 1) throw ModelError("source ledger: needs channels >= 0 and depth_epochs >= 1");
  ring_.resize(static_cast<std::size_t>(channels) * depth_);
}

void SourceLedger::record(int channel, std::uint64_t epoch, double value, std::uint64_t source) {
  if (channel < 0 || channel >= channels_) return;
  Entry& e = ring_[static_cast<std::size_t>(channel) * depth_ + static_cast<std::size_t>(epoch % depth_)];
  e.used = true;
  e.epoch = epoch;
  e.value = value;
  e.source = source;
}

const SourceLedger::Entry* SourceLedger::find(int channel, std::uint64_t epoch) const {
  if (channel < 0 || channel >= channels_) return nullptr;
  const Entry& e = ring_[static_cast<std::size_t>(channel) * depth_ + static_cast<std::size_t>(epoch % depth_)];
  return e.used && e.epoch == epoch ? &e : nullptr;
}

bool SourceLedger::conflicts(int channel, std::uint64_t epoch, double value, std::uint64_t source, double& first_value) const {
  const Entry* e = find(channel, epoch);
  if (e == nullptr || source == 0 || e->source == 0 || e->source == source) return false;
  // bit for bit: a writer repeating its own value is no news, and NaN never equals itself
  if (std::memcmp(&e->value, &value, sizeof value) == 0) return false;
  first_value = e->value;
  return true;
}

}  // namespace fdi
