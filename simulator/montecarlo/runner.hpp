#pragma once
// Runs Monte Carlo trials on a pool of threads. Run r of every trial uses run_seed(seed, r),
// so results are identical for any thread count, and the trials of one experiment share
// their random streams (common random numbers: each magnitude sees the same sensor noise).
#include <cstdint>
#include <functional>
#include <vector>

#include "fdi/simulation/montecarlo.hpp"

namespace fdi::mc {

using ProgressFn = std::function<void(long done, long total)>;

/// outcomes[j][r] is run r of trials[j].
std::vector<std::vector<TrialOutcome>> run_trials(const std::vector<DetectionTrial>& trials, long runs,
                                                  std::uint64_t seed, int threads,
                                                  const ProgressFn& progress = {});

/// Isolation runs: factories[j] makes the strategy for trials[j] (one instance per run).
std::vector<std::vector<IsolationOutcome>> run_isolation_trials(const std::vector<IsolationTrial>& trials,
                                                                const std::vector<StrategyFactory>& factories, long runs,
                                                                std::uint64_t seed, int threads,
                                                                const ProgressFn& progress = {});

/// Runs job(i) for i in [0, total) on `threads` threads (progress from the calling thread); the
/// first exception a job throws stops the others and is rethrown here.
void run_jobs(long total, int threads, const ProgressFn& progress, const std::function<void(long)>& job);

/// A progress bar on stderr when it is a terminal; silent otherwise.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  void operator()(long done, long total);
  void finish();

 private:
  std::string label_;
  bool tty_;
  double start_s_;
};

double monotonic_seconds();

}  // namespace fdi::mc
