// UnitArrayMonitor: isolation. A frozen unit at once; otherwise the channel with the largest
// score when it beats every channel outside its unit by `margin`, confirmed for confirm_s, its
// whole unit when another of its axes fires too.
#include <algorithm>
#include <cmath>

#include "fdi/runtime/unit_array.hpp"

namespace fdi {

// A frozen or dead unit: every axis repeating its last raw value.
bool UnitArrayMonitor::isolate_frozen_unit(long k) {
  for (int g = 0; g < groups_; ++g) {
    const auto& mem = members_[static_cast<std::size_t>(g)];
    bool frozen = true;
    std::uint64_t gm = 0;
    for (int c : mem) {
      const auto u = static_cast<std::size_t>(c);
      frozen = frozen && !isolated_[u] && repeats_[u] + 1 >= s_.stuck_epochs;
      gm |= std::uint64_t{1} << c;
    }
    if (frozen) {
      out_.fault_detected = true;
      out_.statistic = 1.0;
      isolate(gm, k - s_.stuck_epochs + 1, FaultClass::stuck);
      return true;
    }
  }
  return false;
}

// The channel with the largest score, and the best score outside its unit.
int UnitArrayMonitor::best_channel(double& best, double& second) const {
  int best_c = -1;
  for (int c = 0; c < n_; ++c)
    if (!isolated_[static_cast<std::size_t>(c)] && (best_c < 0 || score_[static_cast<std::size_t>(c)] > score_[static_cast<std::size_t>(best_c)])) best_c = c;
  best = best_c >= 0 ? score_[static_cast<std::size_t>(best_c)] : 0.0;
  second = 0.0;
  for (int c = 0; c < n_ && best_c >= 0; ++c)
    if (group_[static_cast<std::size_t>(c)] != group_[static_cast<std::size_t>(best_c)])
      second = std::max(second, score_[static_cast<std::size_t>(c)]);
  return best_c;
}

void UnitArrayMonitor::update_alarm(bool fired, double best) {
  if (fired) {
    in_fault_ = true;
    quiet_ = 0;
  } else if (in_fault_ && best < 0.5 && ++quiet_ >= release_n_) {
    in_fault_ = false;  // a transient: the alarm is over, nothing isolated
    accused_ = -1;
    confirm_count_ = 0;
  }
}

// The clear culprit this epoch (-1: none), counted while it stays the same.
int UnitArrayMonitor::accuse(long k, int acc, std::size_t nw) {
  confirm_count_ = acc >= 0 && acc == accused_ ? confirm_count_ + 1 : (acc >= 0 ? 1 : 0);
  accused_ = acc;
  out_.accused = acc;
  out_.confirmations = static_cast<unsigned>(confirm_count_);
  out_.confidence = std::min(1.0, static_cast<double>(confirm_count_) / static_cast<double>(confirm_n_));
  if (acc >= 0) estimate_fault(k, acc, nw);
  return acc;
}

void UnitArrayMonitor::estimate_fault(long k, int acc, std::size_t nw) {
  out_.fault.channel = acc;
  out_.fault.kind = FaultClass::step;
  // the shortest window that fired: its mean is the fault's size, its start the onset
  for (std::size_t i = 0; i < nw; ++i) {
    const auto u = static_cast<std::size_t>(acc);
    const double past = cum_count_ > window_n_[i] ? cum_[u][static_cast<std::size_t>((cum_head_ - window_n_[i] + cum_len_) % cum_len_)] : 0.0;
    const double d = integral_[u] - past;
    if (std::abs(d) > thresholds_deg_[i]) {
      out_.fault.magnitude = d / (static_cast<double>(window_n_[i]) * dt_s_);
      out_.fault.onset_k = k - static_cast<long>(std::lround(delay_)) - window_n_[i] + 1;
      break;
    }
  }
}

// The confirmed culprit, with its whole unit when another of its axes fires too.
void UnitArrayMonitor::commit(long k, int acc) {
  const int g = group_[static_cast<std::size_t>(acc)];
  std::uint64_t m = std::uint64_t{1} << acc;
  int firing = 0;
  for (int c : members_[static_cast<std::size_t>(g)])
    if (!isolated_[static_cast<std::size_t>(c)] && score_[static_cast<std::size_t>(c)] > 1.0) ++firing;
  if (firing >= 2)
    for (int c : members_[static_cast<std::size_t>(g)])
      if (!isolated_[static_cast<std::size_t>(c)]) m |= std::uint64_t{1} << c;
  const FaultEstimate keep = out_.fault;
  isolate(m, k, FaultClass::step);
  out_.fault = keep;
  out_.fault_detected = true;
}

void UnitArrayMonitor::isolate(std::uint64_t mask, long k, FaultClass kind) {
  int lowest = -1;
  for (int c = 0; c < n_; ++c)
    if ((mask >> c) & 1U) {
      isolated_[static_cast<std::size_t>(c)] = 1;
      if (lowest < 0) lowest = c;
    }
  out_.isolated = lowest;
  out_.isolated_mask = mask;
  out_.fault.channel = lowest;
  out_.fault.kind = kind;
  out_.fault.onset_k = k;
  in_fault_ = false;  // the group goes on without it: a later fault is a new detection
  reset_statistics();
}

}  // namespace fdi
