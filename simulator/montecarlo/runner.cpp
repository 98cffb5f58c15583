#include "runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

namespace fdi::mc {

double monotonic_seconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

namespace {
/// Runs job(t, r) for every trial t and run r on a pool of threads; progress from this thread.
template <class Job>
void run_pool(std::size_t n_trials, long runs, int threads, const ProgressFn& progress, Job run_one) {
  const long total = static_cast<long>(n_trials) * runs;
  std::atomic<long> next{0};
  std::atomic<long> done{0};
  std::mutex mu;
  std::condition_variable cv;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      const long job = next.fetch_add(1);
      if (job >= total) break;
      const auto t = static_cast<std::size_t>(job / runs);
      const long r = job % runs;
      try {
        run_one(t, r);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next.store(total);
      }
      if (done.fetch_add(1) + 1 == total) {
        std::lock_guard<std::mutex> lock(mu);
        cv.notify_all();
      }
    }
  };
  const int n = std::max(1, threads);
  std::vector<std::thread> pool;
  for (int i = 0; i < n; ++i) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mu);
    while (done.load() < total && !error) {
      cv.wait_for(lock, std::chrono::milliseconds(100));
      if (progress) {
        lock.unlock();
        progress(done.load(), total);
        lock.lock();
      }
    }
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  if (progress) progress(total, total);
}
}  // namespace

void run_jobs(long total, int threads, const ProgressFn& progress, const std::function<void(long)>& job) {
  if (total <= 0) return;
  run_pool(1, total, threads, progress, [&](std::size_t, long i) { job(i); });
}

std::vector<std::vector<TrialOutcome>> run_trials(const std::vector<DetectionTrial>& trials, long runs,
                                                  std::uint64_t seed, int threads, const ProgressFn& progress) {
  std::vector<std::vector<TrialOutcome>> out(trials.size(), std::vector<TrialOutcome>(static_cast<std::size_t>(runs)));
  run_pool(trials.size(), runs, threads, progress, [&](std::size_t t, long r) {
    out[t][static_cast<std::size_t>(r)] = run_detection_trial(trials[t], run_seed(seed, static_cast<std::uint64_t>(r)));
  });
  return out;
}

std::vector<std::vector<IsolationOutcome>> run_isolation_trials(const std::vector<IsolationTrial>& trials,
                                                                const std::vector<StrategyFactory>& factories, long runs,
                                                                std::uint64_t seed, int threads, const ProgressFn& progress) {
  std::vector<std::vector<IsolationOutcome>> out(trials.size(), std::vector<IsolationOutcome>(static_cast<std::size_t>(runs)));
  run_pool(trials.size(), runs, threads, progress, [&](std::size_t t, long r) {
    auto strategy = factories[t]();
    out[t][static_cast<std::size_t>(r)] = run_isolation_trial(trials[t], *strategy, run_seed(seed, static_cast<std::uint64_t>(r)));
  });
  return out;
}

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), tty_(isatty(STDERR_FILENO) == 1), start_s_(monotonic_seconds()) {}

void ProgressBar::operator()(long done, long total) {
  if (!tty_ || total <= 0) return;
  constexpr int kWidth = 30;
  const double frac = static_cast<double>(done) / static_cast<double>(total);
  const int filled = static_cast<int>(frac * kWidth);
  const double elapsed = monotonic_seconds() - start_s_;
  const double eta = frac > 0.0 ? elapsed * (1.0 - frac) / frac : 0.0;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r%s [%s] %3d%% %ld/%ld runs  %.1f s elapsed, ~%.1f s left ", label_.c_str(), bar.c_str(),
               static_cast<int>(frac * 100.0), done, total, elapsed, eta);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  const double elapsed = monotonic_seconds() - start_s_;
  if (tty_) std::fprintf(stderr, "\n");
  std::fprintf(stderr, "%s: done in %.2f s\n", label_.c_str(), elapsed);
}

}  // namespace fdi::mc
