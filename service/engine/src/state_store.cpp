#include "fdi/service/state_store.hpp"

#include "fdi/model/fnv1a.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

namespace fdi::service {

namespace {
constexpr const char* kMagic = "fdi-isolation-state";
constexpr int kVersion = 1;

std::uint64_t fnv1a(const std::string& s) { return fnv1a64(s.data(), s.size()); }

std::string hex(std::uint64_t v) { return fmt::format("{:016x}", v); }

std::string errno_text() { return std::strerror(errno); }

/// Letters, digits, '_', '-' and '.' kept; anything else '_' (a name that is a file name).
std::string file_part(const std::string& s) {
  std::string out = s;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  return out;
}

std::vector<double> numbers(std::istringstream& in) {
  std::vector<double> v;
  std::string w;
  while (in >> w) {
    std::size_t used = 0;
    const double x = std::stod(w, &used);
    if (used != w.size()) throw std::invalid_argument(w);
    v.push_back(x);
  }
  return v;
}
}  // namespace

std::string channels_text(const std::vector<int>& channels) {
  std::vector<std::string> parts;
  for (int c : channels) parts.push_back(fmt::format("sensor {} (channel_id {})", c + 1, c));
  return parts.empty() ? std::string("none") : fmt::format("{}", fmt::join(parts, ", "));
}

std::string utc_text(std::int64_t wall_ns) {
  const std::time_t secs = static_cast<std::time_t>(wall_ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return fmt::format("{}.{:03d}Z", buf, static_cast<int>((wall_ns / 1'000'000) % 1000));
}

std::string format_state(const PersistedState& s) {
  std::string body = fmt::format("{} {}\ngroup {}\nhardware {}\n", kMagic, s.version, s.group, hex(s.hardware.hash()));
  body += s.hardware.text();
  body += "isolated";
  for (int c : s.isolated) body += " " + std::to_string(c);
  body += "\nisolated_ns";
  for (std::int64_t t : s.isolated_ns) body += " " + std::to_string(t);
  body += fmt::format("\nwritten_ns {}\nwritten {}\n", s.written_ns, utc_text(s.written_ns));
  return body + "checksum " + hex(fnv1a(body)) + "\n";
}

PersistedState parse_state(const std::string& text, const std::string& file) {
  auto bad = [&](const std::string& why) -> StateError {
    return StateError("state file " + file + ": " + why +
                      "; it cannot be trusted, so the isolations it held are unknown. Check the sensors it names, "
                      "then remove the file (the group then starts with no isolation) or restore a good copy");
  };
  const std::size_t at = text.rfind("checksum ");
  if (at == std::string::npos || (at > 0 && text[at - 1] != '\n')) throw bad("no checksum line (torn or not a state file)");
  const std::string body = text.substr(0, at);
  std::string sum = text.substr(at + 9);
  while (!sum.empty() && (sum.back() == '\n' || sum.back() == '\r')) sum.pop_back();
  if (sum != hex(fnv1a(body))) throw bad("checksum mismatch (torn or edited)");
  PersistedState s;
  std::istringstream lines(body);
  std::string line;
  std::string hardware;
  bool have_magic = false, have_group = false, have_isolated = false;
  try {
    while (std::getline(lines, line)) {
      std::istringstream in(line);
      std::string key;
      in >> key;
      if (key == kMagic) {
        in >> s.version;
        have_magic = true;
        if (s.version != kVersion) throw bad(fmt::format("format version {} (this service reads {})", s.version, kVersion));
      } else if (key == "group") {
        in >> s.group;
        have_group = true;
      } else if (key == "hardware") {
        in >> hardware;
      } else if (key == "mains") {
        in >> s.hardware.mains;
      } else if (key == "helpers") {
        in >> s.hardware.helpers;
      } else if (key == "h") {
        s.hardware.h = numbers(in);
      } else if (key == "helper_axis") {
        s.hardware.helper_axis = numbers(in);
      } else if (key == "isolated") {
        for (double c : numbers(in)) s.isolated.push_back(static_cast<int>(c));
        have_isolated = true;
      } else if (key == "isolated_ns") {
        std::int64_t t = 0;
        while (in >> t) s.isolated_ns.push_back(t);
        if (!in.eof()) throw std::invalid_argument(key);
      } else if (key == "written_ns") {
        in >> s.written_ns;
      }
    }
  } catch (const std::invalid_argument&) {
    throw bad("a value does not parse");
  } catch (const std::out_of_range&) {
    throw bad("a value is out of range");
  }
  if (!have_magic || !have_group || !have_isolated) throw bad("a required line is missing");
  if (s.isolated_ns.size() != s.isolated.size()) throw bad("isolated and isolated_ns differ in length");
  if (hardware != hex(s.hardware.hash())) throw bad("the hardware hash does not match the hardware lines");
  return s;
}

StateStore::StateStore(std::string dir, std::string service_name) : dir_(std::move(dir)), service_(std::move(service_name)) {
  if (dir_.empty()) return;
  struct stat st {};
  if (::stat(dir_.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw StateError("state directory " + dir_ + " does not exist or is not a directory (create it, or set state_dir / --state-dir)");
  if (::access(dir_.c_str(), W_OK) != 0) throw StateError("state directory " + dir_ + " is not writable: " + errno_text());
}

std::string StateStore::path_of(const std::string& group) const {
  return dir_ + "/" + file_part(service_) + "." + file_part(group) + ".state";
}

std::optional<PersistedState> StateStore::load(const std::string& group) const {
  if (!enabled()) return std::nullopt;
  const std::string path = path_of(group);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 && errno == ENOENT) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in || !S_ISREG(st.st_mode))
    throw StateError("state file " + path + ": cannot be read (fix its permissions or remove it)");
  std::ostringstream text;
  text << in.rdbuf();
  PersistedState s = parse_state(text.str(), path);
  if (s.group != group)
    throw StateError("state file " + path + " is group '" + s.group + "''s, not '" + group + "''s (remove or rename it)");
  return s;
}

void StateStore::save(const PersistedState& s) const {
  if (enabled()) write_file_atomically(path_of(s.group), format_state(s));
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw StateError("cannot write " + tmp + ": " + errno_text());
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = errno_text();
      ::close(fd);
      ::unlink(tmp.c_str());
      throw StateError("cannot write " + tmp + ": " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string why = errno_text();
    ::close(fd);
    ::unlink(tmp.c_str());
    throw StateError("cannot fsync " + tmp + ": " + why);
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    throw StateError("cannot rename " + tmp + " to " + path + ": " + why);
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) throw StateError("cannot open directory " + dir + " to fsync it: " + errno_text());
  const int rc = ::fsync(dfd);
  const std::string why = rc != 0 ? errno_text() : std::string();
  ::close(dfd);
  if (rc != 0) throw StateError("cannot fsync directory " + dir + ": " + why);
}

}  // namespace fdi::service
