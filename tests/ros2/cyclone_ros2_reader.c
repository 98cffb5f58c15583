/* A ROS 2 node's subscribers as ROS 2's middleware makes them, on another DDS implementation
 * (Eclipse Cyclone DDS 0.10, C; types from idlc on ros2/idl/ros2_msgs.idl; SHARED ownership,
 * the only one ROS 2 has):
 *  - /diagnostics: topic rt/diagnostics, diagnostic_msgs::msg::dds_::DiagnosticArray_, ROS 2's
 *    default QoS (RELIABLE, VOLATILE, KEEP_LAST 10). One line per status:
 *      diag t_ns=T stamp=S level=L name=N hardware_id=H message=M | k1=v1;k2=v2;...
 *  - /fdi/GROUP/imu: topic rt/fdi/GROUP/imu, sensor_msgs::msg::dds_::Imu_, ROS 2's sensor-data
 *    QoS (BEST_EFFORT, VOLATILE, KEEP_LAST 5), or with IMU_QOS `default` ROS 2's default profile
 *    (RELIABLE, VOLATILE, KEEP_LAST 10). One line per message:
 *      imu t_ns=T stamp_ns=S frame=F w=X,Y,Z cov=C0,...,C8 ocov0=O a=X,Y,Z acov=C0,...,C8
 *  - /fdi/GROUP/health and /fdi/GROUP/calibration: fdi_msgs::msg::dds_::Health_ and
 *    Calibration_, RELIABLE, KEEP_LAST 1, TRANSIENT_LOCAL (a late joiner's profile for state
 *    topics), or with STATE_DURABILITY `volatile` ROS 2's default profile (RELIABLE, VOLATILE,
 *    KEEP_LAST 10). Lines:
 *      health_matched t_ns=T            (when the health reader first matched a writer)
 *      health t_ns=T stamp_ns=S group=G seq=N state=S quantity=Q owner=O strategy=P channels=C isolated=NAME,NAME
 *      calib t_ns=T group=G state=S owner=O items=N first=NAME:VALUE:SIGMA
 * (T: the reader's wall clock at reception), for SECONDS seconds.
 * Exit 0, 1 if no status nor health arrived, 2 on usage errors.
 * usage: cyclone_ros2_reader DOMAIN SECONDS GROUP [sensor_data|default [transient_local|volatile]] */
#define _POSIX_C_SOURCE 200809L
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ros2_msgs.h"

static int64_t wall_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}
static int64_t mono_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

int main(int argc, char** argv) {
  const int qos_ok = argc < 5 || strcmp(argv[4], "sensor_data") == 0 || strcmp(argv[4], "default") == 0;
  const int durability_ok = argc < 6 || strcmp(argv[5], "transient_local") == 0 || strcmp(argv[5], "volatile") == 0;
  if (argc < 4 || argc > 6 || !qos_ok || !durability_ok) {
    fprintf(stderr, "usage: %s DOMAIN SECONDS GROUP [sensor_data|default [transient_local|volatile]]\n", argv[0]);
    return 2;
  }
  const int imu_reliable = argc >= 5 && strcmp(argv[4], "default") == 0;
  const int state_volatile = argc == 6 && strcmp(argv[5], "volatile") == 0;
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const double seconds = atof(argv[2]);
  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "cyclone-diagnostics: dds_create_participant: %s\n", dds_strretcode(-pp));
    return 1;
  }
  dds_entity_t topic = dds_create_topic(pp, &diagnostic_msgs_msg_dds__DiagnosticArray__desc, "rt/diagnostics", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  dds_entity_t reader = topic < 0 ? topic : dds_create_reader(pp, topic, qos, NULL);
  if (reader < 0) {
    fprintf(stderr, "cyclone-diagnostics: cannot create the rt/diagnostics reader: %s\n", dds_strretcode(-reader));
    return 1;
  }
  char imu_name[256];
  snprintf(imu_name, sizeof imu_name, "rt/fdi/%s/imu", argv[3]);
  dds_entity_t imu_topic = dds_create_topic(pp, &sensor_msgs_msg_dds__Imu__desc, imu_name, NULL, NULL);
  dds_qos_t* sensor_qos = dds_create_qos();
  if (imu_reliable) dds_qset_reliability(sensor_qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  else dds_qset_reliability(sensor_qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(sensor_qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(sensor_qos, DDS_HISTORY_KEEP_LAST, imu_reliable ? 10 : 5);
  dds_entity_t imu_reader = imu_topic < 0 ? imu_topic : dds_create_reader(pp, imu_topic, sensor_qos, NULL);
  if (imu_reader < 0) {
    fprintf(stderr, "cyclone-diagnostics: cannot create the %s reader: %s\n", imu_name, dds_strretcode(-imu_reader));
    return 1;
  }
  char health_name[256], calib_name[256];
  snprintf(health_name, sizeof health_name, "rt/fdi/%s/health", argv[3]);
  snprintf(calib_name, sizeof calib_name, "rt/fdi/%s/calibration", argv[3]);
  dds_qos_t* state_qos = dds_create_qos();
  dds_qset_reliability(state_qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(state_qos, state_volatile ? DDS_DURABILITY_VOLATILE : DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(state_qos, DDS_HISTORY_KEEP_LAST, state_volatile ? 10 : 1);
  dds_entity_t health_topic = dds_create_topic(pp, &fdi_msgs_msg_dds__Health__desc, health_name, NULL, NULL);
  dds_entity_t health_reader = health_topic < 0 ? health_topic : dds_create_reader(pp, health_topic, state_qos, NULL);
  dds_entity_t calib_topic = dds_create_topic(pp, &fdi_msgs_msg_dds__Calibration__desc, calib_name, NULL, NULL);
  dds_entity_t calib_reader = calib_topic < 0 ? calib_topic : dds_create_reader(pp, calib_topic, state_qos, NULL);
  if (health_reader < 0 || calib_reader < 0) {
    fprintf(stderr, "cyclone-diagnostics: cannot create the %s and %s readers\n", health_name, calib_name);
    return 1;
  }
  long received = 0, healths = 0;
  int health_matched = 0;
  const int64_t t0 = mono_ns();
  while (mono_ns() - t0 < (int64_t)(seconds * 1e9)) {
    if (!health_matched) {
      dds_subscription_matched_status_t ms;
      if (dds_get_subscription_matched_status(health_reader, &ms) == 0 && ms.current_count > 0) {
        health_matched = 1;
        printf("health_matched t_ns=%lld\n", (long long)wall_ns());
      }
    }
    void* hs[4] = {0};
    dds_sample_info_t hinfos[4];
    const dds_return_t nh = dds_take(health_reader, hs, hinfos, 4, 4);
    for (dds_return_t i = 0; i < nh; i++) {
      if (!hinfos[i].valid_data) continue;
      const fdi_msgs_msg_dds__Health_* h = hs[i];
      printf("health t_ns=%lld stamp_ns=%lld group=%s seq=%llu state=%u quantity=%u owner=%s strategy=%s channels=%u isolated=",
             (long long)wall_ns(), (long long)h->header.stamp.sec * 1000000000 + h->header.stamp.nanosec, h->group_id,
             (unsigned long long)h->message_seq, (unsigned)h->state, (unsigned)h->quantity, h->owner, h->strategy,
             (unsigned)h->channels._length);
      for (uint32_t k = 0; k < h->isolated_channel_names._length; k++) printf("%s%s", k ? "," : "", h->isolated_channel_names._buffer[k]);
      printf("\n");
      healths++;
    }
    if (nh > 0) dds_return_loan(health_reader, hs, nh);
    void* cs[4] = {0};
    dds_sample_info_t cinfos[4];
    const dds_return_t nc = dds_take(calib_reader, cs, cinfos, 4, 4);
    for (dds_return_t i = 0; i < nc; i++) {
      if (!cinfos[i].valid_data) continue;
      const fdi_msgs_msg_dds__Calibration_* c = cs[i];
      printf("calib t_ns=%lld group=%s state=%u owner=%s items=%u", (long long)wall_ns(), c->group_id, (unsigned)c->state, c->owner,
             (unsigned)c->items._length);
      if (c->items._length > 0)
        printf(" first=%s:%.6g:%.6g", c->items._buffer[0].name, c->items._buffer[0].value, c->items._buffer[0].sigma);
      printf("\n");
    }
    if (nc > 0) dds_return_loan(calib_reader, cs, nc);
    void* imus[8] = {0};
    dds_sample_info_t imu_infos[8];
    const dds_return_t m = dds_take(imu_reader, imus, imu_infos, 8, 8);
    for (dds_return_t i = 0; i < m; i++) {
      if (!imu_infos[i].valid_data) continue;
      const sensor_msgs_msg_dds__Imu_* u = imus[i];
      printf("imu t_ns=%lld stamp_ns=%lld frame=%s w=%.9g,%.9g,%.9g cov=", (long long)wall_ns(),
             (long long)u->header.stamp.sec * 1000000000 + u->header.stamp.nanosec, u->header.frame_id, u->angular_velocity.x,
             u->angular_velocity.y, u->angular_velocity.z);
      for (int c = 0; c < 9; c++) printf("%s%.6g", c ? "," : "", u->angular_velocity_covariance[c]);
      printf(" ocov0=%g a=%.9g,%.9g,%.9g acov=", u->orientation_covariance[0], u->linear_acceleration.x, u->linear_acceleration.y,
             u->linear_acceleration.z);
      for (int c = 0; c < 9; c++) printf("%s%.6g", c ? "," : "", u->linear_acceleration_covariance[c]);
      printf("\n");
    }
    if (m > 0) {
      dds_return_loan(imu_reader, imus, m);
      fflush(stdout);
    }
    void* samples[8] = {0};
    dds_sample_info_t infos[8];
    dds_return_t n = dds_take(reader, samples, infos, 8, 8);
    if (n <= 0) {
      dds_sleepfor(DDS_MSECS(5));
      continue;
    }
    const int64_t rx = wall_ns();
    for (dds_return_t i = 0; i < n; i++) {
      if (!infos[i].valid_data) continue;
      const diagnostic_msgs_msg_dds__DiagnosticArray_* a = samples[i];
      for (uint32_t s = 0; s < a->status._length; s++) {
        const diagnostic_msgs_msg_dds__DiagnosticStatus_* st = &a->status._buffer[s];
        printf("diag t_ns=%lld stamp=%d.%09u level=%u name=%s hardware_id=%s message=%s |", (long long)rx, a->header.stamp.sec,
               a->header.stamp.nanosec, (unsigned)st->level, st->name, st->hardware_id, st->message);
        for (uint32_t k = 0; k < st->values._length; k++)
          printf("%s%s=%s", k ? ";" : " ", st->values._buffer[k].key, st->values._buffer[k].value);
        printf("\n");
        received++;
      }
    }
    fflush(stdout);
    dds_return_loan(reader, samples, n);
  }
  dds_delete(pp);
  fprintf(stderr, "cyclone-diagnostics: %ld status(es) and %ld health(s) received\n", received, healths);
  return received > 0 || healths > 0 ? 0 : 1;
}
