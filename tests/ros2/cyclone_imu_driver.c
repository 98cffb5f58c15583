/* Four ROS 2 IMU drivers as ROS 2's middleware makes their publishers, on another DDS
 * implementation (Eclipse Cyclone DDS 0.10, C; types from idlc on ros2/idl/ros2_msgs.idl):
 * sensor_msgs/msg/Imu on /imu1/data .. /imu4/data (DDS topics rt/imu1/data .., type
 * sensor_msgs::msg::dds_::Imu_, no key), QoS `default` (ROS 2's default profile: RELIABLE,
 * VOLATILE, KEEP_LAST 10) or `sensor_data` (BEST_EFFORT, KEEP_LAST 5). Each unit on its own
 * clock: unit u samples at RATE_u Hz (100, 250, 400, 1000) with its own phase, stamps
 * header.stamp with the wall clock at the sample's instant and publishes each sample as it is
 * taken. Every unit measures the same body rate w(t) = (20 sin(0.9 t), 15 sin(1.3 t + 1),
 * 10 sin(0.7 t + 2)) deg/s plus its own white noise (0.3 deg/s) and bias, in rad/s; from
 * STEP_S seconds on, unit STEP_UNIT's axis STEP_AXIS reads STEP_DEG_S more. Prints one line
 * at the end: cyclone-imu-driver: published N samples (per unit: ...), t0_ns=T.
 * usage: cyclone_imu_driver DOMAIN SECONDS default|sensor_data STEP_UNIT STEP_AXIS STEP_DEG_S STEP_S */
#define _POSIX_C_SOURCE 200809L
#include <dds/dds.h>
#include <math.h>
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

/* a deterministic normal deviate per (unit, sample, axis): no shared state */
static double noise(unsigned u, long n, int a) {
  unsigned long long x = (unsigned long long)(u * 1315423911u) ^ ((unsigned long long)n * 2654435761u) ^ ((unsigned long long)a << 40);
  double s = 0.0;
  for (int i = 0; i < 12; i++) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    s += (double)(x % 1000000) / 1e6;
  }
  return s - 6.0; /* sum of 12 uniforms: ~N(0, 1) */
}

int main(int argc, char** argv) {
  if (argc != 8 || (strcmp(argv[3], "default") != 0 && strcmp(argv[3], "sensor_data") != 0)) {
    fprintf(stderr, "usage: %s DOMAIN SECONDS default|sensor_data STEP_UNIT STEP_AXIS STEP_DEG_S STEP_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const double seconds = atof(argv[2]);
  const int reliable = strcmp(argv[3], "default") == 0;
  const int step_unit = atoi(argv[4]), step_axis = atoi(argv[5]);
  const double step_deg_s = atof(argv[6]), step_s = atof(argv[7]);
  const double rates[4] = {100.0, 250.0, 400.0, 1000.0};
  const double phases_s[4] = {0.0037, 0.0011, 0.0006, 0.0002};
  const double bias_deg_s[4][3] = {{0.2, -0.1, 0.05}, {-0.3, 0.1, 0.0}, {0.1, 0.25, -0.15}, {0.0, -0.2, 0.1}};
  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "cyclone-imu-driver: dds_create_participant: %s\n", dds_strretcode(-pp));
    return 1;
  }
  dds_qos_t* qos = dds_create_qos();
  if (reliable) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
  }
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_entity_t writers[4];
  for (int u = 0; u < 4; u++) {
    char name[64];
    snprintf(name, sizeof name, "rt/imu%d/data", u + 1);
    dds_entity_t topic = dds_create_topic(pp, &sensor_msgs_msg_dds__Imu__desc, name, NULL, NULL);
    writers[u] = topic < 0 ? topic : dds_create_writer(pp, topic, qos, NULL);
    if (writers[u] < 0) {
      fprintf(stderr, "cyclone-imu-driver: cannot create the %s writer: %s\n", name, dds_strretcode(-writers[u]));
      return 1;
    }
  }
  dds_delete_qos(qos);
  /* wait (at most 10 s) for each topic's reader */
  for (int waited = 0; waited < 1000; waited++) {
    int all = 1;
    for (int u = 0; u < 4; u++) {
      dds_publication_matched_status_t st;
      if (dds_get_publication_matched_status(writers[u], &st) != DDS_RETCODE_OK || st.current_count < 1) all = 0;
    }
    if (all) break;
    dds_sleepfor(DDS_MSECS(10));
  }
  dds_sleepfor(DDS_MSECS(200));
  const int64_t t0 = wall_ns();
  long next[4] = {0, 0, 0, 0}, published = 0, per_unit[4] = {0, 0, 0, 0};
  sensor_msgs_msg_dds__Imu_ m;
  memset(&m, 0, sizeof m);
  m.orientation.w = 1.0;
  m.orientation_covariance[0] = -1.0;
  m.linear_acceleration_covariance[0] = -1.0;
  char frames[4][32];
  for (;;) {
    /* the earliest sample due next, of any unit */
    int u = 0;
    double due = 1e300;
    for (int k = 0; k < 4; k++) {
      const double t = phases_s[k] + (double)next[k] / rates[k];
      if (t < due) {
        due = t;
        u = k;
      }
    }
    if (due > seconds) break;
    const int64_t due_ns = t0 + (int64_t)llround(due * 1e9);
    for (int64_t now = wall_ns(); now < due_ns; now = wall_ns()) {
      const int64_t left = due_ns - now;
      if (left > 200000) dds_sleepfor(left - 100000);
    }
    const double w[3] = {20.0 * sin(0.9 * due), 15.0 * sin(1.3 * due + 1.0), 10.0 * sin(0.7 * due + 2.0)};
    double v[3];
    for (int a = 0; a < 3; a++) {
      v[a] = w[a] + bias_deg_s[u][a] + 0.3 * noise((unsigned)u, next[u], a);
      if (u == step_unit && a == step_axis && due >= step_s) v[a] += step_deg_s;
    }
    m.header.stamp.sec = (int32_t)(due_ns / 1000000000);
    m.header.stamp.nanosec = (uint32_t)(due_ns % 1000000000);
    snprintf(frames[u], sizeof frames[u], "imu%d_link", u + 1);
    m.header.frame_id = frames[u];
    m.angular_velocity.x = v[0] * 3.14159265358979323846 / 180.0;
    m.angular_velocity.y = v[1] * 3.14159265358979323846 / 180.0;
    m.angular_velocity.z = v[2] * 3.14159265358979323846 / 180.0;
    if (dds_write(writers[u], &m) == DDS_RETCODE_OK) {
      published++;
      per_unit[u]++;
    }
    next[u]++;
  }
  dds_sleepfor(DDS_MSECS(500)); /* reliable: let the last ones be acknowledged */
  printf("cyclone-imu-driver: published %ld samples (per unit: %ld %ld %ld %ld), t0_ns=%lld\n", published, per_unit[0],
         per_unit[1], per_unit[2], per_unit[3], (long long)t0);
  dds_delete(pp);
  return 0;
}
