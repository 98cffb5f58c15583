/* A late joiner of another DDS implementation (Eclipse Cyclone DDS 0.10, C), its types from
 * idlc on idl/fdi.idl alone: joins the domain JOINS times in a row, each time a new participant
 * and an fdi/health reader, and times the first valid health sample of group gyro. The reader's QoS:
 *   shared, exclusive: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 (the contract's), that ownership;
 *   default: Cyclone's default reader QoS, nothing set (BEST_EFFORT, VOLATILE, KEEP_LAST 1, SHARED);
 *   ros2: ROS 2's default profile as rmw_cyclonedds makes it (RELIABLE, VOLATILE, KEEP_LAST 10,
 *         SHARED): a VOLATILE reader gets no stored sample, only what is written after it matched.
 * Per join:
 *   cyclone-latejoin: join I matched_ms=M after_match_ms=A after_create_ms=C state=S
 * (M: creation of the participant and reader to the subscription-matched callback; A: that
 * callback to the first sample; C: creation to the first sample), then
 *   cyclone-latejoin: summary joins=N missing=K over_limit=L max_after_match_ms=.. median_after_match_ms=..
 *                     max_after_create_ms=.. median_after_create_ms=..
 * Exit 0, 1 if a join got nothing within 5 s, 2 on usage errors.
 * usage: cyclone_latejoin DOMAIN JOINS LIMIT_MS shared|exclusive|default|ros2 */
#define _POSIX_C_SOURCE 200809L
#include <dds/dds.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fdi.h"

#define MAX_JOINS 1000
#define WAIT_MS 5000
#define PAUSE_MS 200

static int64_t now_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

static _Atomic int64_t matched_ns, first_ns;
static _Atomic int first_state;

static void on_matched(dds_entity_t reader, const dds_subscription_matched_status_t status, void* arg) {
  (void)reader;
  (void)arg;
  int64_t zero = 0;
  if (status.current_count_change > 0) atomic_compare_exchange_strong(&matched_ns, &zero, now_ns());
}

static void on_data(dds_entity_t reader, void* arg) {
  (void)arg;
  void* samples[8] = {0};
  dds_sample_info_t infos[8];
  dds_return_t n;
  while ((n = dds_take(reader, samples, infos, 8, 8)) > 0) {
    for (dds_return_t i = 0; i < n; i++) {
      const fdi_msg_Health* h = samples[i];
      if (!infos[i].valid_data || strcmp(h->group_id, "gyro") != 0) continue;
      int64_t zero = 0;
      if (atomic_compare_exchange_strong(&first_ns, &zero, now_ns())) atomic_store(&first_state, (int)h->state);
    }
    dds_return_loan(reader, samples, n);
  }
}

static int cmp(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}
static double median(double* v, int n) {
  if (n == 0) return 0;
  qsort(v, (size_t)n, sizeof *v, cmp);
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}
static double max_of(const double* v, int n) {
  double m = 0;
  for (int i = 0; i < n; i++)
    if (v[i] > m) m = v[i];
  return m;
}

int main(int argc, char** argv) {
  if (argc != 5 || (strcmp(argv[4], "shared") != 0 && strcmp(argv[4], "exclusive") != 0 && strcmp(argv[4], "default") != 0 &&
                    strcmp(argv[4], "ros2") != 0)) {
    fprintf(stderr, "usage: %s DOMAIN JOINS LIMIT_MS shared|exclusive|default|ros2\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  int joins = atoi(argv[2]);
  const double limit_ms = atof(argv[3]);
  const int exclusive = strcmp(argv[4], "exclusive") == 0;
  if (joins < 1 || joins > MAX_JOINS) {
    fprintf(stderr, "cyclone-latejoin: JOINS must be 1..%d\n", MAX_JOINS);
    return 2;
  }
  static double after_match[MAX_JOINS], after_create[MAX_JOINS];
  int got = 0, missing = 0, over = 0;
  dds_qos_t* qos = dds_create_qos();
  if (strcmp(argv[4], "ros2") == 0) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  } else if (strcmp(argv[4], "default") != 0) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_ownership(qos, exclusive ? DDS_OWNERSHIP_EXCLUSIVE : DDS_OWNERSHIP_SHARED);
  }
  dds_listener_t* listener = dds_create_listener(NULL);
  dds_lset_subscription_matched(listener, on_matched);
  dds_lset_data_available(listener, on_data);
  for (int i = 1; i <= joins; i++) {
    atomic_store(&matched_ns, 0);
    atomic_store(&first_ns, 0);
    const int64_t t0 = now_ns();
    dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
    if (pp < 0) {
      fprintf(stderr, "cyclone-latejoin: dds_create_participant: %s\n", dds_strretcode(-pp));
      return 1;
    }
    dds_entity_t topic = dds_create_topic(pp, &fdi_msg_Health_desc, "fdi/health", NULL, NULL);
    dds_entity_t reader = topic < 0 ? topic : dds_create_reader(pp, topic, qos, listener);
    if (reader < 0) {
      fprintf(stderr, "cyclone-latejoin: cannot create the fdi/health reader: %s\n", dds_strretcode(-reader));
      return 1;
    }
    while (atomic_load(&first_ns) == 0 && now_ns() - t0 < (int64_t)WAIT_MS * 1000000) dds_sleepfor(DDS_MSECS(1));
    dds_delete(pp); /* the listener runs no more once its reader is gone */
    const int64_t m = atomic_load(&matched_ns), f = atomic_load(&first_ns);
    if (f == 0) {
      missing++;
      printf("cyclone-latejoin: join %d got no health within %d ms (matched %s)\n", i, WAIT_MS, m ? "yes" : "never");
      fflush(stdout);
      continue;
    }
    const double a = m && f > m ? (double)(f - m) / 1e6 : 0.0, c = (double)(f - t0) / 1e6;
    after_match[got] = a;
    after_create[got] = c;
    got++;
    if (a > limit_ms) over++;
    const int s = atomic_load(&first_state);
    const char* names[] = {"NOMINAL", "FAULT_DETECTED", "ISOLATED", "DEGRADED", "STALE"};
    printf("cyclone-latejoin: join %d matched_ms=%.1f after_match_ms=%.1f after_create_ms=%.1f state=%s\n", i,
           m ? (double)(m - t0) / 1e6 : -1.0, a, c, s >= 0 && s <= 4 ? names[s] : "?");
    fflush(stdout);
    dds_sleepfor(DDS_MSECS(PAUSE_MS));
  }
  dds_delete_listener(listener);
  dds_delete_qos(qos);
  const double mm = max_of(after_match, got), mc = max_of(after_create, got);
  printf("cyclone-latejoin: summary joins=%d missing=%d over_limit=%d max_after_match_ms=%.1f median_after_match_ms=%.1f "
         "max_after_create_ms=%.1f median_after_create_ms=%.1f\n",
         joins, missing, over, mm, median(after_match, got), mc, median(after_create, got));
  return missing ? 1 : 0;
}
