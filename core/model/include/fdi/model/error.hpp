#pragma once
#include <stdexcept>
#include <string>

namespace fdi {
/// A model or parameter the core cannot work with (rank-deficient H, coplanar triad,
/// negative sigma, ...). Thrown during set-up only; per-sample code never throws.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
}  // namespace fdi
