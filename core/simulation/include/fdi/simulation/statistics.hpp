#pragma once
// Interval estimates and reliability formulas.
namespace fdi {

struct Interval {
  double low;
  double high;
};

/// Clopper-Pearson interval for x successes in n trials at confidence 1 - alpha
/// (eq. 3.9; x = 0 gives eq. 3.10, x = n gives eq. 3.11). Fractions in [0, 1].
Interval clopper_pearson(long x, long n, double alpha = 0.05);

// Reliability of sec. 4.7 as functions of one sensor's reliability R = exp(-lambda t).
double reliability_r4(double r);     // eq. 4.4: four sensors in series
double reliability_r5(double r);     // eq. 4.5: five mains, any one may fail
double reliability_r5aux(double r);  // eq. 4.6: four mains + aux used only after a failure
/// eq. 4.8: a cluster of n members works while at most max_failed have failed.
double reliability_cluster(double r, int n = 12, int max_failed = 4);
double reliability_r5cl(double r, int n = 12, int max_failed = 4);  // eq. 4.7

/// Mean and sample standard deviation (n - 1) accumulated in one pass (Welford).
class RunningStats {
 public:
  void add(double x);
  long count() const { return n_; }
  double mean() const { return mean_; }
  /// Sample std; 0 when count < 2.
  double stddev() const;

 private:
  long n_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
};

}  // namespace fdi
