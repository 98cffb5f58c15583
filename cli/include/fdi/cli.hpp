#pragma once
// The one rule every executable follows for its command line (CLI11): --help prints and exits
// 0; any usage error (an unknown option, an option the subcommand does not take, a number that
// does not parse whole, a missing value) prints one line and the hint to --help on stderr and
// exits 2, like a configuration error. --version prints "<name> <version> (<git revision>)" and
// exits 0. After parsing, main runs its body through fdi::run_main (fdi/app.hpp).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "fdi/app.hpp"

namespace fdi::cli {

/// Exit status of a usage error (and of a configuration error).
inline constexpr int kUsageError = 2;

/// Parses argv into app. Returns -1 when the program should go on, else its exit status
/// (0 after --help, kUsageError after a usage error).
inline int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // prints the help on stdout, 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n"
              << "Run with --help for more information.\n";
    return kUsageError;
  }
  return -1;
}

/// A new application with the project's conventions: a description, --help on every
/// subcommand, --version, and the usage-error footer.
inline void conventions(CLI::App& app) {
  app.set_help_flag("-h,--help", "print this help and exit");
  app.set_version_flag("--version", app::version_line(app.get_name()), "print the version and the git revision and exit");
  app.footer("Exit status: 0 ok, 1 runtime failure, 2 bad arguments or configuration.");
}

/// A whole number in [lo, hi], for Option::transform (not check, which would discard the edit):
/// only decimal digits pass (CLI11 alone reads "010" as octal and "0x10" as hex), leading zeros
/// dropped. The error: "expected <what>, got '<text>'", or without `what` "expects a whole
/// number between lo and hi, got '<text>'".
inline CLI::Validator whole_number(long lo, long hi, const std::string& what = "") {
  return CLI::Validator(
      [lo, hi, what](std::string& v) -> std::string {
        const std::string bad = what.empty() ? "expects a whole number between " + std::to_string(lo) + " and " +
                                                   std::to_string(hi) + ", got '" + v + "'"
                                             : "expected " + what + ", got '" + v + "'";
        const bool negative = !v.empty() && v[0] == '-';
        const std::size_t first = negative ? 1 : 0;
        if (v.size() == first || v.find_first_not_of("0123456789", first) != std::string::npos) return bad;
        errno = 0;
        const long long x = std::strtoll(v.c_str(), nullptr, 10);
        if (errno != 0 || x < lo || x > hi) return bad;
        v = std::to_string(x);  // what CLI11 converts next, in base 0: no leading zero left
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
      "");
}

}  // namespace fdi::cli
