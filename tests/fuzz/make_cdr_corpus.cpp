// Writes the seed corpus of the `cdr` fuzz target: valid serialized messages of every topic,
// each file one selector byte (the type, as fuzz_cdr.cpp reads it) followed by the payload
// with its encapsulation header. Run once by hand (tests/fuzz/README.md):
//   fuzz-make-cdr-corpus tests/fuzz/corpus/cdr
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "fdi.h"
#include "fdiPubSubTypes.h"

namespace {

std::string g_dir;

template <typename Type, typename T>
void write(std::uint8_t which, const std::string& name, T& m) {
  Type type;
  eprosima::fastrtps::rtps::SerializedPayload_t p(type.getSerializedSizeProvider(&m)() + 8);
  if (!type.serialize(&m, &p)) {
    std::fprintf(stderr, "cannot serialize %s\n", name.c_str());
    std::exit(1);
  }
  std::ofstream out(g_dir + "/" + name, std::ios::binary);
  out.put(static_cast<char>(which));
  out.write(reinterpret_cast<const char*>(p.data), static_cast<std::streamsize>(p.length));
  std::printf("%s: %u bytes\n", name.c_str(), p.length + 1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz-make-cdr-corpus DIR\n");
    return 2;
  }
  g_dir = argv[1];
  using namespace fdi::msg;
  {
    Sample s;
    s.group_id("gyro");
    s.channel_id(2);
    s.epoch(800);
    s.timestamp_ns(8'000'000'000);
    s.quantity(ANGULAR_RATE_DEG_S);
    s.value(0.35);
    write<SamplePubSubType>(0, "sample_gyro", s);
    s.group_id("imu");
    s.channel_id(11);
    write<SamplePubSubType>(0, "sample_imu", s);
  }
  {
    UnitSample u;
    u.group_id("imu");
    u.unit_id(3);
    u.epoch(120);
    u.timestamp_ns(1'000'000'000);
    u.value({0.1, -0.2, 0.3});
    write<UnitSamplePubSubType>(1, "unit_sample_imu", u);
  }
  {
    Health h;
    h.group_id("gyro");
    h.state(ISOLATED);
    ChannelStatus c;
    c.channel_id(2);
    c.state(CHANNEL_ISOLATED);
    c.reason_mask(REASON_ISOLATED);
    h.channels().push_back(c);
    h.isolated_channels().push_back(2);
    write<HealthPubSubType>(2, "health_isolated", h);
  }
  {
    Recovered r;
    r.group_id("gyro");
    r.epoch(797);
    r.input_epoch(800);
    r.estimate({0.5, -0.25, 1.0});
    r.channels_used_mask(0xb);
    r.gdop(1.7);
    r.state(ISOLATED);
    write<RecoveredPubSubType>(3, "recovered", r);
  }
  {
    Calibration c;
    c.group_id("imu");
    c.state(TRACKING);
    CalibrationItem i;
    i.name("bias_deg_s");
    i.unit_id(1);
    i.channel_id(4);
    i.value(0.01);
    i.sigma(0.001);
    c.items().push_back(i);
    write<CalibrationPubSubType>(4, "calibration", c);
  }
  {
    Command c;
    c.request_id("op-1");
    c.group_id("gyro");
    c.kind(CLEAR_ISOLATION);
    c.channel_id(-1);
    write<CommandPubSubType>(5, "command_clear", c);
    c.kind(RECALIBRATE);
    c.group_id("imu");
    write<CommandPubSubType>(5, "command_recalibrate", c);
    c.kind(SWITCH_STRATEGY);
    c.group_id("gyro");
    c.argument("groups/parity_glr.yaml");
    write<CommandPubSubType>(5 + 8, "command_switch_secured", c);
  }
  {
    CommandReply r;
    r.request_id("op-1");
    r.service("fdi-service");
    r.group_id("gyro");
    r.kind(CLEAR_ISOLATION);
    r.reason("released channel 2");
    write<CommandReplyPubSubType>(6, "command_reply", r);
  }
  return 0;
}
