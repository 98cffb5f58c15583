// Persisted isolations (service/dds/state_store.hpp): the file's format, what it refuses, and
// the atomic write under SIGKILL at random moments.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "fdi/config/group_config.hpp"
#include "fdi/service/state_store.hpp"

using namespace fdi;
using namespace fdi::service;

namespace {

GroupModel group(const std::string& name) {
  return config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/" + name + ".yaml");
}

std::string temp_dir() {
  std::string t = (std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + std::string("/fdi-state.XXXXXX");
  REQUIRE(mkdtemp(t.data()) != nullptr);
  return t;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Version i of a state: its content follows from i alone, so a loaded file can be checked to
/// be exactly one of the versions written (never a mix); the channel list's length changes.
PersistedState version(const HardwareSignature& hw, long i) {
  PersistedState s;
  s.group = "gyro";
  s.hardware = hw;
  for (long c = 0; c < i % 4; ++c) {
    s.isolated.push_back(static_cast<int>((i + c) % 4));
    s.isolated_ns.push_back(1'700'000'000'000'000'000 + i * 1000 + c);
  }
  s.written_ns = 1'700'000'000'000'000'000 + i;
  return s;
}

/// The writer a naive service would use: the file rewritten in place.
void write_in_place(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  std::size_t done = 0;
  while (done < text.size()) {  // in small pieces, as a larger file would be
    const std::size_t n = std::min<std::size_t>(16, text.size() - done);
    if (::write(fd, text.data() + done, n) <= 0) break;
    done += n;
  }
  ::close(fd);
}

struct KillStats {
  int bad = 0;    // loads that failed or gave something that is not one of the versions written
  int fresh = 0;  // loads of a version the round's own child wrote (the kill hit a busy writer)
  long writes = 0;  // versions the children got through, in all
};

/// Forks a child rewriting the state in a tight loop (version first, first + 1, ...), SIGKILLs
/// it after a random delay, `rounds` times; after each kill loads the file.
KillStats kill_rounds(const std::string& dir, bool atomic, int rounds) {
  const StateStore store(dir, "it-service");
  const HardwareSignature hw = signature_of(group("aux_sensor"));
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_us(0, 5000);  // up to a few fsynced writes
  long first = 0;
  KillStats st;
  store.save(version(hw, first));  // a file exists from the start
  for (int r = 0; r < rounds; ++r) {
    first += 1'000'000;
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      for (long i = first;; ++i) {
        if (atomic) {
          try {
            store.save(version(hw, i));
          } catch (...) {
            _exit(3);
          }
        } else {
          write_in_place(store.path_of("gyro"), format_state(version(hw, i)));
        }
      }
    }
    // once the child got going (a version of its own on disk, up to 2 s on a loaded machine),
    // a random moment of its write loop
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (std::chrono::steady_clock::now() < give_up) {
      try {
        const auto now = store.load("gyro");
        if (now && now->written_ns - 1'700'000'000'000'000'000 >= first) break;
      } catch (const StateError&) {  // the in-place writer's torn files: keep polling
      }
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    REQUIRE(WIFSIGNALED(status));
    try {
      const auto got = store.load("gyro");
      if (!got) {
        ++st.bad;
        continue;
      }
      const long i = got->written_ns - 1'700'000'000'000'000'000;
      const PersistedState want = version(hw, i);
      if (format_state(*got) != format_state(want)) ++st.bad;
      if (i >= first) {
        ++st.fresh;
        st.writes += i - first + 1;
      }
    } catch (const StateError&) {
      ++st.bad;
    }
  }
  return st;
}

}  // namespace

TEST_CASE("a state file round-trips, and a torn or edited one is refused naming the file", "[state]") {
  const HardwareSignature hw = signature_of(group("aux_sensor"));
  PersistedState s = version(hw, 7);
  const std::string text = format_state(s);
  const PersistedState back = parse_state(text, "x.state");
  CHECK(back.group == "gyro");
  CHECK(back.isolated == s.isolated);
  CHECK(back.isolated_ns == s.isolated_ns);
  CHECK(back.written_ns == s.written_ns);
  CHECK(back.hardware.hash() == hw.hash());
  CHECK(format_state(back) == text);
  // torn: any prefix
  for (std::size_t n : {std::size_t{0}, std::size_t{10}, text.size() / 2, text.size() - 3})
    CHECK_THROWS_WITH(parse_state(text.substr(0, n), "x.state"), Catch::Contains("state file x.state") && Catch::Contains("remove the file"));
  // edited: one channel changed
  std::string edited = text;
  edited.replace(edited.find("isolated 3"), 10, "isolated 2");
  CHECK_THROWS_WITH(parse_state(edited, "x.state"), Catch::Contains("checksum mismatch"));
}

TEST_CASE("the hardware signature ignores the strategy and names what changed", "[state]") {
  const HardwareSignature aux = signature_of(group("aux_sensor")), glr = signature_of(group("parity_glr"));
  CHECK(aux.hash() == glr.hash());  // same hardware, another strategy and its settings
  CHECK(describe_difference(aux, glr).empty());
  const HardwareSignature five = signature_of(group("five_main"));
  CHECK(aux.hash() != five.hash());
  CHECK_THAT(describe_difference(aux, five), Catch::Contains("main channels 4 -> 5") && Catch::Contains("helper channels 1 -> 0"));
  HardwareSignature moved = aux;
  moved.h[3] += 0.01;  // channel 1's axis
  CHECK_THAT(describe_difference(aux, moved), Catch::Contains("geometry (H) of channel_id 1 changed"));
}

TEST_CASE("a store: no file is no state, a file of another group or an unreadable directory is refused", "[state]") {
  const std::string dir = temp_dir();
  const StateStore store(dir, "it service");
  CHECK(store.path_of("gyro") == dir + "/it_service.gyro.state");
  CHECK_FALSE(store.load("gyro").has_value());
  const HardwareSignature hw = signature_of(group("aux_sensor"));
  store.save(version(hw, 3));
  const auto got = store.load("gyro");
  REQUIRE(got);
  CHECK(got->isolated == version(hw, 3).isolated);
  // the file of gyro copied to accel's name
  { std::ofstream(store.path_of("accel")) << read(store.path_of("gyro")); }
  CHECK_THROWS_WITH(store.load("accel"), Catch::Contains("group 'gyro''s, not 'accel''s"));
  CHECK_THROWS_AS(StateStore(dir + "/missing", "x"), StateError);
  CHECK_FALSE(StateStore("", "x").enabled());
  CHECK(std::system(("rm -rf '" + dir + "'").c_str()) == 0);
}

TEST_CASE("SIGKILL during writes, 200 times: the file always loads as one of the versions written", "[state][kill]") {
  const std::string dir = temp_dir();
  const KillStats st = kill_rounds(dir, true, 200);
  WARN("atomic writer: " << st.bad << " bad loads in 200 kills; " << st.fresh << " kills hit a child that had written (" << st.writes
                         << " versions written in all)");
  CHECK(st.bad == 0);
  CHECK(st.fresh >= 190);  // the kills land in the writer's loop, not before its first write
  // no temp file is left that a later load could mistake for the state (it is overwritten)
  CHECK(std::system(("rm -rf '" + dir + "'").c_str()) == 0);
}

TEST_CASE("the kill test catches a writer that rewrites the file in place", "[state][kill]") {
  // what the test above would see with a non-atomic writer: torn files, detected by the checksum
  const std::string dir = temp_dir();
  const KillStats st = kill_rounds(dir, false, 200);
  WARN("in-place writer: " << st.bad << " torn files detected in 200 kills");
  CHECK(st.bad > 0);
  CHECK(std::system(("rm -rf '" + dir + "'").c_str()) == 0);
}
