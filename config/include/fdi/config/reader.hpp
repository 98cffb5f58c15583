#pragma once
// The one generic YAML reader: parse, then validate through Node, which knows the file, the
// 1-based line and the dotted key of every value, so every error reads
// `file:line: key 'a.b.c': message`. yaml-cpp stays out of this header (Node is pimpl'd).
// The schemas (sensor model, group, faults here; service, scenario, experiment next to their
// programs) are written against Node only.
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace fdi::config {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when the file itself cannot be read
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// Where a document came from: the name used in errors and the directory relative paths in
/// it are resolved against.
struct Source {
  std::string file;
  std::string dir;
};

/// One key of a mapping as written: its name and 1-based line.
struct KeyRef {
  std::string name;
  int line = 0;
};

/// One plugin setting: the dotted key (lists as key[i]), the scalar text and its "file:line".
struct FlatSetting {
  std::string key;
  std::string value;
  std::string source;
};

/// A YAML value with the file and dotted key it came from. Cheap to copy.
class Node {
 public:
  int line() const;
  const std::string& key() const;
  const Source& source() const;

  [[noreturn]] void fail(const std::string& message) const;
  /// Fails at this node's line, naming its child `name` (e.g. a missing key).
  [[noreturn]] void fail_key(const std::string& name, const std::string& message) const;

  bool is_map() const;
  bool is_seq() const;
  bool is_scalar() const;
  void require_map() const;
  /// Rejects keys not in `allowed` and duplicated keys, naming the offending key's line.
  void allow_only(const std::set<std::string>& allowed) const;
  /// The keys of a mapping in file order (empty for anything else).
  std::vector<KeyRef> keys() const;

  bool has(const std::string& name) const;
  /// Child `name`, or nullopt when absent; present without a value fails.
  std::optional<Node> opt(const std::string& name) const;
  /// Child `name`; fails "missing required key" when absent.
  Node at(const std::string& name) const;

  // Typed getters: each fails naming this node when the value does not fit.
  std::string text() const;
  double number() const;  // finite
  double non_negative() const;
  double positive() const;
  long integer(long lo, long hi) const;
  bool boolean() const;  // true/yes or false/no
  std::vector<Node> items() const;  // a list
  std::vector<double> numbers() const;  // a number or a non-empty list of numbers

  /// `rel` resolved against the directory of this node's file (absolute paths unchanged).
  std::string resolve(const std::string& rel) const;
  /// For a key that is either a path to a file of `kind` or the same mapping inline: nullopt
  /// when it is a mapping, else the resolved path, which must exist.
  std::optional<std::string> file_reference(const std::string& kind) const;

  /// Every scalar under this node as a dotted key (lists as key[i]) -> text, with its
  /// "file:line"; top-level keys in `skip` are left out. For plugin settings.
  std::vector<FlatSetting> flatten(const std::set<std::string>& skip = {}) const;

  struct Impl;

 private:
  friend class Document;
  explicit Node(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

/// A parsed YAML file (or text). Malformed YAML and unreadable files are ConfigErrors.
class Document {
 public:
  /// Reads and parses `path`; relative paths inside resolve against its directory.
  static Document load(const std::string& path);
  /// Parses text; `file` names it in errors, `base_dir` resolves relative paths.
  static Document parse(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");

  /// The whole document (key "", line 1 when it has none).
  Node root() const;
  /// The value of the file's single top-level key, which must be `expected`.
  Node top(const std::string& expected) const;

 private:
  Document(std::shared_ptr<const Source> src, std::shared_ptr<const Node::Impl> root);
  std::shared_ptr<const Source> src_;
  std::shared_ptr<const Node::Impl> root_;
};

/// The directory part of `path` ("." when it has none).
std::string dir_of(const std::string& path);

}  // namespace fdi::config
