#pragma once
// What the fuzz targets share: a reader that turns the fuzz bytes into values (running out of
// bytes gives zeros, never an error), the invariant check that aborts (a libFuzzer crash, a
// failed fuzz.replay_<target> test) and where the source tree's configs are.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#ifndef FDI_SOURCE_DIR
#error "FDI_SOURCE_DIR must name the source tree (tests/fuzz/fuzz.cmake defines it)"
#endif

namespace fdi::fuzz {

/// A broken invariant: says which and aborts (libFuzzer saves the input as crash-*).
#define FDI_FUZZ_CHECK(cond, what)                                                            \
  do {                                                                                        \
    if (!(cond)) {                                                                            \
      std::fprintf(stderr, "fuzz invariant broken at %s:%d: %s (%s)\n", __FILE__, __LINE__, \
                   what, #cond);                                                              \
      std::abort();                                                                           \
    }                                                                                         \
  } while (0)

inline std::string source_path(const std::string& rel) { return std::string(FDI_SOURCE_DIR) + "/" + rel; }

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  bool empty() const { return n_ == 0; }
  std::size_t left() const { return n_; }
  template <typename T>
  T take() {
    T v{};
    const std::size_t k = n_ < sizeof(T) ? n_ : sizeof(T);
    if (k > 0) std::memcpy(&v, p_, k);
    p_ += k;
    n_ -= k;
    return v;
  }
  std::uint8_t byte() { return take<std::uint8_t>(); }
  /// The rest of the bytes, as they are.
  std::string rest() {
    std::string s(reinterpret_cast<const char*>(p_), n_);
    p_ += n_;
    n_ = 0;
    return s;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

}  // namespace fdi::fuzz
