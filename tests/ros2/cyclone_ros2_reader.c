/* A ROS 2 node's subscribers as ROS 2's middleware makes them, on another DDS implementation
 * (Eclipse Cyclone DDS 0.10, C; types from idlc on ros2/idl/ros2_msgs.idl; SHARED ownership,
 * the only one ROS 2 has):
 *  - /diagnostics: topic rt/diagnostics, diagnostic_msgs::msg::dds_::DiagnosticArray_, ROS 2's
 *    default QoS (RELIABLE, VOLATILE, KEEP_LAST 10). One line per status:
 *      diag t_ns=T stamp=S level=L name=N hardware_id=H message=M | k1=v1;k2=v2;...
 *  - /fdi/GROUP/imu: topic rt/fdi/GROUP/imu, sensor_msgs::msg::dds_::Imu_, ROS 2's sensor-data
 *    QoS (BEST_EFFORT, VOLATILE, KEEP_LAST 5), or with IMU_QOS `default` ROS 2's default profile
 *    (RELIABLE, VOLATILE, KEEP_LAST 10). One line per message:
 *      imu t_ns=T stamp_ns=S frame=F w=X,Y,Z cov=C0,...,C8 ocov0=O acov0=A
 * (T: the reader's wall clock at reception), for SECONDS seconds.
 * Exit 0, 1 if no status arrived, 2 on usage errors.
 * usage: cyclone_ros2_reader DOMAIN SECONDS GROUP [sensor_data|default] */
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
  if (argc != 4 && !(argc == 5 && (strcmp(argv[4], "sensor_data") == 0 || strcmp(argv[4], "default") == 0))) {
    fprintf(stderr, "usage: %s DOMAIN SECONDS GROUP [sensor_data|default]\n", argv[0]);
    return 2;
  }
  const int imu_reliable = argc == 5 && strcmp(argv[4], "default") == 0;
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
  long received = 0;
  const int64_t t0 = mono_ns();
  while (mono_ns() - t0 < (int64_t)(seconds * 1e9)) {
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
      printf(" ocov0=%g acov0=%g\n", u->orientation_covariance[0], u->linear_acceleration_covariance[0]);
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
  fprintf(stderr, "cyclone-diagnostics: %ld status(es) received\n", received);
  return received > 0 ? 0 : 1;
}
