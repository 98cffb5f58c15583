#pragma once
// The one app pattern every executable follows (docs/architecture.md, "The shape"): main parses
// its command line (fdi/cli.hpp), then hands its body to run_main, which maps what the body
// throws to the exit status in this one place; a DDS app's Application stops on SIGINT/SIGTERM
// through StopSignal.
//
//   exit 0  the body returned 0 (or what it returned)
//   exit 2  fdi::UsageError: "<name>: <what>" and the hint to --help;
//           fdi::SetupError, and every type the main lists as ConfigErrors (fdi::config::ConfigError,
//           whose what() reads "file:line: key 'a.b': message", a bad security file, a plugin
//           that does not load...): one line "<name>: <what>"
//   exit 1  any other std::exception: "<name>: <what>"
#include <atomic>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace fdi {

/// A mistake on the command line found after parsing (an option a subcommand cannot use with
/// another, a missing FILE): exit 2, its line and the hint to --help.
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// A value the program was given that it cannot run with (an option's value the set-up refuses,
/// a bad FDI_DOMAIN_ID, a bad Fast DDS profiles file): exit 2, one line.
struct SetupError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace app {
/// Prints "<name>: <what>" on stderr.
void report(const std::string& name, const char* what);
/// "<name> <version> (<git revision>)": what --version prints (fdi/cli.hpp's conventions()).
std::string version_line(const std::string& name);
/// PROJECT_VERSION, and `git describe --always --dirty` of the source tree at build time
/// ("unknown" outside a git checkout).
const char* version();
const char* git_revision();

template <class... ConfigErrors>
struct Guard;
template <>
struct Guard<> {
  template <class Body>
  static int run(const std::string&, Body& body) {
    return body();
  }
};
template <class E, class... Rest>
struct Guard<E, Rest...> {
  template <class Body>
  static int run(const std::string& name, Body& body) {
    try {
      return Guard<Rest...>::run(name, body);
    } catch (const E& e) {
      report(name, e.what());
      return 2;
    }
  }
};
}  // namespace app

/// Runs body (an int() callable: the program after its command line) and returns the exit
/// status the table above gives for what it throws. ConfigErrors: the exception types this
/// program's configuration can fail with (each one line, exit 2).
template <class... ConfigErrors, class Body>
int run_main(const std::string& name, Body&& body) {
  try {
    return app::Guard<SetupError, ConfigErrors...>::run(name, body);
  } catch (const UsageError& e) {
    app::report(name, (std::string(e.what()) + "\nRun with --help for more information.").c_str());
    return 2;
  } catch (const std::exception& e) {
    app::report(name, e.what());
    return 1;
  }
}

/// Runs f, a step of the set-up: a std::invalid_argument it throws (a value it refuses) becomes a
/// SetupError (exit 2), where the same exception once running would be a runtime failure.
template <class F>
decltype(auto) setup(F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const UsageError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw SetupError(e.what());
  }
}

/// SIGINT and SIGTERM for as long as it lives: each sets requested() and calls the attached
/// app's stop() (from the signal handler: stop() must only store atomics or do what is
/// async-signal-safe). A signal before attach() is remembered and stops the app as it attaches.
/// One per process (main's); its handlers stay installed until the process exits (a signal after
/// it went only sets requested()).
class StopSignal {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  /// Whether SIGINT or SIGTERM arrived.
  static bool requested();
  /// From now on a signal calls app.stop(); at once if one already arrived. detach() (or the
  /// destructor) before the app goes.
  template <class App>
  void attach(App& app) {
    attach_raw([](void* a) { static_cast<App*>(a)->stop(); }, &app);
  }
  void detach();

 private:
  void attach_raw(void (*stop)(void*), void* app);
};

}  // namespace fdi
