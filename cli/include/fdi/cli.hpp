#pragma once
// The one rule every executable follows for its command line (CLI11): --help prints and exits
// 0; any usage error (an unknown option, an option the subcommand does not take, a number that
// does not parse whole, a missing value) prints one line and the hint to --help on stderr and
// exits 2, like a configuration error.
#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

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
/// subcommand, and the usage-error footer.
inline void conventions(CLI::App& app) {
  app.set_help_flag("-h,--help", "print this help and exit");
  app.footer("Exit status: 0 ok, 1 runtime failure, 2 bad arguments or configuration.");
}

}  // namespace fdi::cli
