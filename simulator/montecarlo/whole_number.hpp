#pragma once
// Whole-number options: CLI11 alone reads "010" as octal and "0x10" as hex; this transform
// lets only decimal digits pass, within [lo, hi], leading zeros dropped. Give it to
// Option::transform: Option::check would discard the edit.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdlib>
#include <string>

namespace fdi::mc {

inline CLI::Validator whole_number(long lo, long hi) {
  return CLI::Validator(
      [lo, hi](std::string& v) -> std::string {
        const std::string bad = "expects a whole number between " + std::to_string(lo) + " and " + std::to_string(hi) +
                                ", got '" + v + "'";
        const bool negative = !v.empty() && v[0] == '-';
        const std::size_t first = negative ? 1 : 0;
        if (v.size() == first || v.find_first_not_of("0123456789", first) != std::string::npos) return bad;
        errno = 0;
        const long long x = std::strtoll(v.c_str(), nullptr, 10);
        if (errno != 0 || x < lo || x > hi) return bad;
        v = std::to_string(x);  // what CLI11 converts next, in base 0: no leading zero left
        return "";
      },
      "");
}

}  // namespace fdi::mc
