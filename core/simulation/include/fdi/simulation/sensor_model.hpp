#pragma once
// Sensor model, eq. 2.33-2.35:
//   m_k = (H + S) w_k + B_k + nu_k + F_k,   B_{k+1} = B_k + eta_k * dt,
// B_0 ~ N(0, sigma_B0), nu ~ N(0, sigma_nu), eta ~ N(0, sigma_eta), independent per sensor,
// S drawn once per assembly with zero mean, then clipped at the sensor's range.
#include <cstdint>
#include <string>
#include <vector>

#include "fdi/simulation/faults.hpp"
#include "fdi/model/geometry.hpp"
#include "fdi/model/sensor_spec.hpp"
#include "fdi/simulation/rng.hpp"

namespace fdi {


/// Purposes of the per-channel random streams (part of the stream seed).
enum class Stream : std::uint64_t { bias_initial = 1, noise = 2, bias_walk = 3, misalignment = 4, fault = 5 };

/// One assembly of n sensors for one run: holds B_k, S and the random streams. Pure: time
/// and truth are passed in. The same (seed) gives bit-identical output.
class SensorArray {
 public:
  SensorArray(const MatrixX3& h, std::vector<SensorSpec> specs, double dt_s, std::uint64_t seed);

  int channels() const { return static_cast<int>(specs_.size()); }
  /// Adds a fault to one channel (0-based channel inside spec); several may be added.
  void add_fault(const FaultSpec& fault, std::uint64_t seed);
  /// Produces the n raw measurements of epoch k (time t_s = k dt) for true rate w.
  void sample(long k, const Eigen::Vector3d& w_true_deg_s, double* out);
  const Eigen::VectorXd& bias_deg_s() const { return bias_; }

 private:
  MatrixX3 h_actual_;  // H + S
  std::vector<SensorSpec> specs_;
  double dt_s_;
  Eigen::VectorXd bias_;
  std::vector<Rng> noise_rng_;
  std::vector<Rng> walk_rng_;
  std::vector<FaultInjector> faults_;
};

}  // namespace fdi
