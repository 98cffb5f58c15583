#pragma once
// The DDS tools' shared command-line pieces on top of fdi/cli.hpp: the --domain option and
// number checks that take a value only if it parses whole (`4x`, `2.5` for a count: usage
// errors, exit status 2).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include "fdi/cli.hpp"

namespace fdi::dds {

/// A whole number in [lo, hi], or "expected <what>, got '<text>'".
inline CLI::Validator whole_number(long lo, long hi, const std::string& what) {
  return CLI::Validator(
      [lo, hi, what](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long v = std::strtol(text.c_str(), &end, 10);
        if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
          return "expected " + what + ", got '" + text + "'";
        return "";
      },
      "");  // no description: the help's type name and text say it
}

/// A finite number > 0, or "expected <what>, got '<text>'".
inline CLI::Validator positive_number(const std::string& what = "a positive number") {
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (text.empty() || end == text.c_str() || *end != '\0' || !(x > 0) || !std::isfinite(x))
          return "expected " + what + ", got '" + text + "'";
        return "";
      },
      "");  // no description: the help's type name and text say it
}

/// --domain N, a DDS domain id 0..232.
inline CLI::Option* add_domain_option(CLI::App& app, int& domain, const std::string& description) {
  return app.add_option("--domain", domain, description)
      ->type_name("N")
      ->check(whole_number(0, 232, "a DDS domain id from 0 to 232"));
}

}  // namespace fdi::dds
