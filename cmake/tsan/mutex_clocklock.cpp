// ThreadSanitizer build only (FDI_SANITIZE_THREAD, cmake/FdiSanitizers.cmake links this into
// every executable). Fast DDS 2.9.1 takes its timed mutexes with pthread_mutex_clocklock
// (libstdc++'s timed_mutex::try_lock_until on steady_clock, glibc >= 2.30), which the TSan
// runtimes of Debian bookworm (GCC 12's libtsan, clang 14's) do not intercept: TSan then never
// sees those locks taken, reports their unlocks as "unlock of an unlocked mutex" and loses the
// happens-before edges they make (false races on everything they guard). This definition,
// found before glibc's by the dynamic linker, waits with pthread_mutex_timedlock instead, which
// TSan does intercept. The deadline is carried over to CLOCK_REALTIME once, at the call: a
// realtime clock step during the wait would stretch or shorten it (test builds only).
#include <pthread.h>

#include <cerrno>
#include <ctime>

extern "C" int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock, const struct timespec* abstime) {
  if (clock == CLOCK_REALTIME) return pthread_mutex_timedlock(mutex, abstime);
  if (clock != CLOCK_MONOTONIC) return EINVAL;
  timespec now_mono{}, now_real{};
  clock_gettime(CLOCK_MONOTONIC, &now_mono);
  clock_gettime(CLOCK_REALTIME, &now_real);
  long long rel_ns = (static_cast<long long>(abstime->tv_sec) - now_mono.tv_sec) * 1000000000LL +
                     (abstime->tv_nsec - now_mono.tv_nsec);
  if (rel_ns < 0) rel_ns = 0;
  long long real_ns = static_cast<long long>(now_real.tv_sec) * 1000000000LL + now_real.tv_nsec + rel_ns;
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(real_ns / 1000000000LL);
  deadline.tv_nsec = static_cast<long>(real_ns % 1000000000LL);
  return pthread_mutex_timedlock(mutex, &deadline);
}
