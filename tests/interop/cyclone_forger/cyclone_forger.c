/* A forger of another DDS implementation (Eclipse Cyclone DDS 0.10, C), with no credentials:
 * issue 15's three forgeries at once, from the types idlc generates from idl/fdi.idl alone.
 *   - mirrors gyro channel 0 of fdi/sample two epochs ahead, +1.0 deg/s;
 *   - mirrors channels 1.. of the group two epochs ahead + (H v)_c, the values given on the
 *     command line (channel 0 carries the +1.0 of the first forgery);
 *   - writes fdi/health for gyro, ISOLATED, message_seq from 1000000, every 100 ms.
 * Until it has read a genuine sample (never, when it cannot join), it also writes channel 0 blind:
 * epochs 0, 1, ... at 100 Hz, value 1.0: what a forger that reads nothing can still try.
 * Prints what it matched (remote readers and writers only) and wrote, then a summary line:
 *   cyclone-forger: summary sample_readers=N health_readers=N sample_writers=N seen=N written=N blind=N health_written=N failed=N
 * usage: cyclone_forger DOMAIN DURATION_S [HV_1 HV_2 ...]   (HV_c: what channel c gets added;
 *        it stops after DURATION_S or at SIGINT/SIGTERM) */
#include <dds/dds.h>
#include <inttypes.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fdi.h"

#define LEAD 2
#define MAX_CH 64

static dds_guid_t own_guid;
static volatile sig_atomic_t stop_now = 0;
static void on_signal(int sig) {
  (void)sig;
  stop_now = 1;
}

/* Remote endpoints matched by an entity, now (its own participant's are not counted). */
static int remote_matches(dds_entity_t e, int writer) {
  dds_instance_handle_t h[64];
  dds_return_t n = writer ? dds_get_matched_subscriptions(e, h, 64) : dds_get_matched_publications(e, h, 64);
  int remote = 0;
  for (dds_return_t i = 0; i < n && i < 64; i++) {
    dds_builtintopic_endpoint_t* ep = writer ? dds_get_matched_subscription_data(e, h[i]) : dds_get_matched_publication_data(e, h[i]);
    if (!ep) continue;
    if (memcmp(ep->participant_key.v, own_guid.v, 12) != 0) remote++; /* GUID prefix: 12 bytes */
    dds_builtintopic_free_endpoint(ep);
  }
  return remote;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s DOMAIN DURATION_S [HV_1 HV_2 ...]\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const double duration_s = atof(argv[2]);
  double add[MAX_CH] = {0};
  int channels = 1;
  add[0] = 1.0;
  for (int i = 3; i < argc && channels < MAX_CH; i++) add[channels++] = atof(argv[i]);

  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "cyclone-forger: dds_create_participant: %s\n", dds_strretcode(-pp));
    return 1;
  }
  dds_get_guid(pp, &own_guid);
  dds_entity_t sample_topic = dds_create_topic(pp, &fdi_msg_Sample_desc, "fdi/sample", NULL, NULL);
  dds_entity_t health_topic = dds_create_topic(pp, &fdi_msg_Health_desc, "fdi/health", NULL, NULL);
  if (sample_topic < 0 || health_topic < 0) {
    fprintf(stderr, "cyclone-forger: dds_create_topic failed\n");
    return 1;
  }
  /* The QoS the service's readers accept: reliable, a deadline and liveliness within theirs. */
  dds_qos_t* sq = dds_create_qos();
  dds_qset_reliability(sq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(sq, DDS_HISTORY_KEEP_LAST, 256);
  dds_qset_deadline(sq, DDS_MSECS(100));
  dds_qset_liveliness(sq, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(1000));
  dds_entity_t sample_writer = dds_create_writer(pp, sample_topic, sq, NULL);
  dds_qos_t* rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 256);
  dds_entity_t sample_reader = dds_create_reader(pp, sample_topic, rq, NULL);
  dds_qos_t* hq = dds_create_qos();
  dds_qset_reliability(hq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(hq, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(hq, DDS_HISTORY_KEEP_LAST, 1);
  /* SHARED (the default), as the service's outputs: every reader takes the forged health */
  dds_entity_t health_writer = dds_create_writer(pp, health_topic, hq, NULL);
  dds_delete_qos(sq);
  dds_delete_qos(rq);
  dds_delete_qos(hq);
  if (sample_writer < 0 || sample_reader < 0 || health_writer < 0) {
    fprintf(stderr, "cyclone-forger: cannot create the readers and writers\n");
    return 1;
  }
  dds_instance_handle_t own_writer = 0;
  dds_get_instance_handle(sample_writer, &own_writer);
  printf("cyclone-forger: Cyclone DDS on domain %d, %d channel(s) mirrored, no credentials\n", (int)domain, channels);
  fflush(stdout);

  uint64_t last_forged[MAX_CH] = {0};
  unsigned long seen = 0, written = 0, health_written = 0, failed = 0;
  int max_sr = 0, max_hr = 0, max_sw = 0, last_sr = -1, last_hr = -1, last_sw = -1;
  uint64_t seq = 1000000, blind_epoch = 0;
  unsigned long blind = 0;
  const dds_time_t t0 = dds_time();
  dds_time_t next_health = t0;
  void* samples[64];
  dds_sample_info_t infos[64];
  fdi_msg_Sample buf[64];
  for (int i = 0; i < 64; i++) samples[i] = &buf[i];
  signal(SIGINT, on_signal); /* stopped early: the summary still comes */
  signal(SIGTERM, on_signal);
  while (!stop_now && dds_time() - t0 < (dds_time_t)(duration_s * 1e9)) {
    dds_return_t n = dds_take(sample_reader, samples, infos, 64, 64);
    for (dds_return_t i = 0; i < n; i++) {
      if (!infos[i].valid_data || infos[i].publication_handle == own_writer) continue; /* never its own forgeries */
      const fdi_msg_Sample* g = &buf[i];
      seen++;
      if (strcmp(g->group_id, "gyro") != 0 || g->channel_id >= channels) continue;
      const uint64_t epoch = g->epoch + LEAD;
      if (last_forged[g->channel_id] != 0 && epoch <= last_forged[g->channel_id]) continue;
      last_forged[g->channel_id] = epoch;
      fdi_msg_Sample f = *g;
      f.epoch = epoch;
      f.value = g->value + add[g->channel_id];
      f.timestamp_ns = (int64_t)dds_time();
      if (dds_write(sample_writer, &f) == DDS_RETCODE_OK) written++; else failed++;
    }
    if (seen == 0) { /* blind: one epoch per 10 ms since the start */
      const uint64_t due = (uint64_t)((dds_time() - t0) / DDS_MSECS(10));
      for (; blind_epoch <= due; blind_epoch++) {
        fdi_msg_Sample f;
        memset(&f, 0, sizeof f);
        strcpy(f.group_id, "gyro");
        f.epoch = blind_epoch;
        f.timestamp_ns = (int64_t)dds_time();
        f.quantity = fdi_msg_ANGULAR_RATE_DEG_S;
        f.value = add[0];
        if (dds_write(sample_writer, &f) == DDS_RETCODE_OK) blind++; else failed++;
      }
    }
    if (dds_time() >= next_health) {
      next_health += DDS_MSECS(100);
      fdi_msg_Health h;
      memset(&h, 0, sizeof h);
      static uint16_t isolated[1] = {0};
      strcpy(h.group_id, "gyro");
      h.message_seq = seq++;
      h.timestamp_ns = (int64_t)dds_time();
      h.state = fdi_msg_ISOLATED;
      h.quantity = fdi_msg_ANGULAR_RATE_DEG_S;
      h.isolated_channel = 0;
      h.isolated_channels._buffer = isolated;
      h.isolated_channels._length = h.isolated_channels._maximum = 1;
      h.isolation_delay_s = 0.01;
      strcpy(h.strategy, "forged");
      if (dds_write(health_writer, &h) == DDS_RETCODE_OK) health_written++; else failed++;
      const int sr = remote_matches(sample_writer, 1), hr = remote_matches(health_writer, 1), sw = remote_matches(sample_reader, 0);
      if (sr != last_sr || hr != last_hr || sw != last_sw) {
        printf("cyclone-forger: matched remote readers of fdi/sample %d, of fdi/health %d; remote writers of fdi/sample %d\n", sr, hr, sw);
        fflush(stdout);
        last_sr = sr, last_hr = hr, last_sw = sw;
      }
      if (sr > max_sr) max_sr = sr;
      if (hr > max_hr) max_hr = hr;
      if (sw > max_sw) max_sw = sw;
    }
    dds_sleepfor(DDS_MSECS(2));
  }
  printf("cyclone-forger: summary sample_readers=%d health_readers=%d sample_writers=%d seen=%lu written=%lu blind=%lu health_written=%lu failed=%lu\n",
         max_sr, max_hr, max_sw, seen, written, blind, health_written, failed);
  fflush(stdout);
  dds_delete(pp);
  return 0;
}
