#include "fdi/simulation/sensor_model.hpp"

#include <algorithm>
#include <cmath>

#include "fdi/model/error.hpp"

namespace fdi {

SensorArray::SensorArray(const MatrixX3& h, std::vector<SensorSpec> specs, double dt_s,
                         std::uint64_t seed)
    : h_actual_(h), specs_(std::move(specs)), dt_s_(dt_s), bias_(h.rows()) {
  if (static_cast<long>(specs_.size()) != h.rows())
    throw ModelError("sensor array: " + std::to_string(specs_.size()) + " specs for " +
                     std::to_string(h.rows()) + " axes");
  const int n = channels();
  noise_rng_.reserve(n);
  walk_rng_.reserve(n);
  for (int i = 0; i < n; ++i) {
    const auto ch = static_cast<std::uint64_t>(i);
    Rng bias_rng(derive_seed(seed, ch, static_cast<std::uint64_t>(Stream::bias_initial)));
    bias_(i) = specs_[i].bias_initial_sigma_deg_s * bias_rng.normal();  // B_0
    if (specs_[i].misalignment_sigma_rad > 0.0) {
      Rng mis(derive_seed(seed, ch, static_cast<std::uint64_t>(Stream::misalignment)));
      for (int j = 0; j < 3; ++j) h_actual_(i, j) += specs_[i].misalignment_sigma_rad * mis.normal();
    }
    noise_rng_.emplace_back(derive_seed(seed, ch, static_cast<std::uint64_t>(Stream::noise)));
    walk_rng_.emplace_back(derive_seed(seed, ch, static_cast<std::uint64_t>(Stream::bias_walk)));
  }
}

void SensorArray::add_fault(const FaultSpec& fault, std::uint64_t seed) {
  if (fault.channel < 0 || fault.channel >= channels())
    throw ModelError("fault channel " + std::to_string(fault.channel + 1) + " does not exist (group has " +
                     std::to_string(channels()) + " channels)");
  faults_.emplace_back(fault, dt_s_, derive_seed(seed, static_cast<std::uint64_t>(fault.channel),
                                                 static_cast<std::uint64_t>(Stream::fault),
                                                 faults_.size()));
}

void SensorArray::sample(long k, const Eigen::Vector3d& w_true_deg_s, double* out) {
  const int n = channels();
  for (int i = 0; i < n; ++i) {
    const SensorSpec& s = specs_[i];
    // eq. 2.35 without F: (H + S) w + B + nu
    double m = h_actual_(i, 0) * w_true_deg_s(0) + h_actual_(i, 1) * w_true_deg_s(1) +
               h_actual_(i, 2) * w_true_deg_s(2) + bias_(i);
    if (s.noise_sigma_deg_s > 0.0) m += s.noise_sigma_deg_s * noise_rng_[i].normal();
    out[i] = m;
    // eq. 2.34: B_{k+1} = B_k + eta_k dt
    if (s.bias_rw_sigma_deg_s > 0.0) bias_(i) += s.bias_rw_sigma_deg_s * walk_rng_[i].normal() * dt_s_;
  }
  for (auto& f : faults_) {
    const int c = f.spec().channel;
    out[c] = f.apply(k, out[c]);
  }
  for (int i = 0; i < n; ++i) out[i] = std::clamp(out[i], -specs_[i].range_deg_s, specs_[i].range_deg_s);
}

}  // namespace fdi
