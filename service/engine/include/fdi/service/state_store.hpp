#pragma once
// Persisted isolations: each group's isolated main channels in a small file of the
// service's state directory, `<service name>.<group id>.state`, rewritten atomically on every
// change of the set (temp file in the same directory, fsync, rename, fsync of the directory),
// so that a SIGKILL at any moment leaves either the old file or the new one, never a torn one.
// The file carries a format version, the group id, the group's hardware signature (channels,
// H, helpers: what a replaced strategy does not change) and a checksum of all of it.
// docs/service.md, "Persisted isolations".
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdi/model/group_model.hpp"
#include "fdi/model/hardware_signature.hpp"

namespace fdi::service {

/// A state file that exists but cannot be read or trusted (torn, edited, another format): the
/// service refuses to start (exit 2) rather than put a sensor it had isolated back into the
/// estimate unnoticed. The message names the file and what to do.
class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One group's persisted isolations.
struct PersistedState {
  int version = 1;
  std::string group;
  HardwareSignature hardware;
  std::vector<int> isolated;    // main channel ids, in the order they were isolated
  std::vector<std::int64_t> isolated_ns;  // when each was (wall clock, ns since the Unix epoch)
  std::int64_t written_ns = 0;  // wall clock [ns since the Unix epoch] of the write
};

/// The file's text (checksum last) and back; parse throws StateError naming `file`.
std::string format_state(const PersistedState& s);
PersistedState parse_state(const std::string& text, const std::string& file);
/// "2026-12-18T03:10:04.123Z"
std::string utc_text(std::int64_t wall_ns);
/// "sensor 3 (channel_id 2), sensor 4 (channel_id 3)" for log lines; "none" when empty.
std::string channels_text(const std::vector<int>& channels);

class StateStore {
 public:
  /// dir "" = persistence off (every call a no-op). The directory must exist.
  StateStore(std::string dir, std::string service_name);
  bool enabled() const { return !dir_.empty(); }
  const std::string& dir() const { return dir_; }
  /// The file of one group.
  std::string path_of(const std::string& group) const;
  /// The group's file, or nullopt when there is none; throws StateError when it exists but is
  /// unreadable, torn, edited or of another group.
  std::optional<PersistedState> load(const std::string& group) const;
  /// Writes atomically (see above); throws StateError on any failure (the old file stays).
  void save(const PersistedState& s) const;

 private:
  std::string dir_;
  std::string service_;
};

/// The atomic write itself: `text` to `path` through a temp file in the same directory, fsync,
/// rename, fsync of the directory. Throws StateError.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace fdi::service
