#include "fdi/app.hpp"

#include <csignal>
#include <cstdio>
#include <iostream>

namespace fdi {
namespace app {

void report(const std::string& name, const char* what) { std::cerr << name << ": " << what << std::endl; }

std::string version_line(const std::string& name) { return name + " " + version() + " (" + git_revision() + ")"; }

const char* version() { return FDI_VERSION; }

}  // namespace app

namespace {
// What a signal calls: one pointer, so the handler sees the function and its app together.
struct Target {
  void (*stop)(void*);
  void* app;
};
std::atomic<bool> g_requested{false};
std::atomic<const Target*> g_target{nullptr};
Target g_slot{nullptr, nullptr};
static_assert(std::atomic<const Target*>::is_always_lock_free, "a signal handler needs a lock-free atomic");

extern "C" void on_stop_signal(int) {
  g_requested.store(true);
  if (const Target* t = g_target.load()) t->stop(t->app);
}
}  // namespace

StopSignal::StopSignal() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

// The handlers stay until the process exits: a second SIGINT or SIGTERM during the teardown
// after main's app is gone (a test's stop after its kill -INT, a second Ctrl-C, systemd's
// SIGTERM after a stop request) only sets the flag, never kills the process half torn down.
StopSignal::~StopSignal() { detach(); }

bool StopSignal::requested() { return g_requested.load(); }

void StopSignal::attach_raw(void (*stop)(void*), void* app) {
  g_target.store(nullptr);
  g_slot = Target{stop, app};
  g_target.store(&g_slot);
  if (g_requested.load()) stop(app);
}

void StopSignal::detach() { g_target.store(nullptr); }

}  // namespace fdi
