#include "fdi/config/reader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fdi::config {

namespace fs = std::filesystem;

ConfigError::ConfigError(std::string file, int line, std::string key, const std::string& message)
    : std::runtime_error([&] {
        std::ostringstream os;
        os << file;
        if (line > 0) os << ':' << line;
        os << ": ";
        if (!key.empty()) os << "key '" << key << "': ";
        os << message;
        return os.str();
      }()),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

struct Node::Impl {
  YAML::Node node;
  std::string key;
  std::shared_ptr<const Source> src;
  int fallback_line;  // the parent's line, for values yaml-cpp gives no mark
};

namespace {

std::string join_key(const std::string& parent, const std::string& child) {
  return parent.empty() ? child : parent + "." + child;
}

YAML::Node load_text(const std::string& yaml, const std::string& file) {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, 0, "", std::string("malformed YAML: ") + e.what());
  }
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ConfigError(path, 0, "", "is a directory, not a config file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, "", "cannot open file (missing or unreadable)");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void flatten_into(const YAML::Node& n, const std::string& prefix, const std::string& file, int line,
                  const std::set<std::string>& skip, std::vector<FlatSetting>& out) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (prefix.empty() && skip.count(k)) continue;
      flatten_into(it->second, join_key(prefix, k), file, it->first.Mark().line + 1, skip, out);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      flatten_into(n[i], prefix + "[" + std::to_string(i) + "]", file, n[i].Mark().line + 1, skip, out);
  } else if (n.IsScalar()) {
    out.push_back({prefix, n.Scalar(), file + ":" + std::to_string(line)});
  }
}

}  // namespace

Node::Node(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

int Node::line() const {
  const YAML::Mark m = impl_->node.Mark();
  return m.line >= 0 ? m.line + 1 : impl_->fallback_line;
}
const std::string& Node::key() const { return impl_->key; }
const Source& Node::source() const { return *impl_->src; }

void Node::fail(const std::string& message) const { throw ConfigError(impl_->src->file, line(), impl_->key, message); }
void Node::fail_key(const std::string& name, const std::string& message) const {
  throw ConfigError(impl_->src->file, line(), join_key(impl_->key, name), message);
}

bool Node::is_map() const { return impl_->node.IsMap(); }
bool Node::is_seq() const { return impl_->node.IsSequence(); }
bool Node::is_scalar() const { return impl_->node.IsScalar(); }

void Node::require_map() const {
  if (!is_map()) fail("expected a mapping of keys to values");
}

void Node::allow_only(const std::set<std::string>& allowed) const {
  require_map();
  const YAML::Node& node = impl_->node;
  const std::string& file = impl_->src->file;
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Mark m = it->first.Mark();
    const int ln = m.line >= 0 ? m.line + 1 : line();
    if (!it->first.IsScalar()) throw ConfigError(file, ln, impl_->key, "keys must be plain names");
    const std::string name = it->first.Scalar();
    if (!seen.insert(name).second) throw ConfigError(file, ln, join_key(impl_->key, name), "duplicate key");
    if (!allowed.count(name)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(file, ln, join_key(impl_->key, name), "unknown key (expected one of: " + list + ")");
    }
  }
}

std::vector<KeyRef> Node::keys() const {
  std::vector<KeyRef> out;
  if (!is_map()) return out;
  for (auto it = impl_->node.begin(); it != impl_->node.end(); ++it)
    out.push_back({it->first.Scalar(), it->first.Mark().line + 1});
  return out;
}

bool Node::has(const std::string& name) const { return impl_->node.IsMap() && impl_->node[name].IsDefined(); }

std::optional<Node> Node::opt(const std::string& name) const {
  require_map();
  YAML::Node child = impl_->node[name];
  if (!child.IsDefined()) return std::nullopt;
  Node c(std::make_shared<const Impl>(Impl{child, join_key(impl_->key, name), impl_->src, line()}));
  if (child.IsNull()) c.fail("has no value");
  return c;
}

Node Node::at(const std::string& name) const {
  auto c = opt(name);
  if (!c) fail_key(name, "missing required key");
  return *c;
}

std::string Node::text() const {
  if (!is_scalar()) fail("expected a text value");
  return impl_->node.Scalar();
}

double Node::number() const {
  if (!is_scalar()) fail("expected a number");
  double v = 0.0;
  try {
    v = impl_->node.as<double>();
  } catch (const YAML::Exception&) {
    fail("expected a number, got '" + impl_->node.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail("must be a finite number");
  return v;
}

double Node::non_negative() const {
  const double v = number();
  if (v < 0.0) fail("must be >= 0, got " + impl_->node.Scalar());
  return v;
}

double Node::positive() const {
  const double v = number();
  if (!(v > 0.0)) fail("must be > 0, got " + impl_->node.Scalar());
  return v;
}

long Node::integer(long lo, long hi) const {
  if (!is_scalar()) fail("expected a whole number");
  long long v = 0;
  try {
    v = impl_->node.as<long long>();
  } catch (const YAML::Exception&) {
    fail("expected a whole number, got '" + impl_->node.Scalar() + "'");
  }
  if (v < lo || v > hi) fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  return static_cast<long>(v);
}

bool Node::boolean() const {
  const std::string v = text();
  if (v == "true" || v == "yes") return true;
  if (v == "false" || v == "no") return false;
  fail("expected true or false");
}

std::vector<Node> Node::items() const {
  if (!is_seq()) fail("expected a list");
  std::vector<Node> out;
  for (std::size_t i = 0; i < impl_->node.size(); ++i)
    out.push_back(Node(std::make_shared<const Impl>(
        Impl{impl_->node[i], impl_->key + "[" + std::to_string(i) + "]", impl_->src, line()})));
  return out;
}

std::vector<double> Node::numbers() const {
  if (is_scalar()) return {number()};
  std::vector<double> out;
  for (const auto& c : items()) out.push_back(c.number());
  if (out.empty()) fail("the list is empty");
  return out;
}

std::string Node::resolve(const std::string& rel) const {
  const fs::path p(rel);
  return p.is_absolute() ? rel : (fs::path(impl_->src->dir) / p).lexically_normal().string();
}

std::optional<std::string> Node::file_reference(const std::string& kind) const {
  if (is_map()) return std::nullopt;
  const std::string rel = text();
  const std::string path = resolve(rel);
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(kind + " file '" + rel + "' not found (looked for " + path + ")");
  return path;
}

std::vector<FlatSetting> Node::flatten(const std::set<std::string>& skip) const {
  std::vector<FlatSetting> out;
  flatten_into(impl_->node, "", impl_->src->file, line(), skip, out);
  return out;
}

Document::Document(std::shared_ptr<const Source> src, std::shared_ptr<const Node::Impl> root)
    : src_(std::move(src)), root_(std::move(root)) {}

Document Document::parse(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  auto src = std::make_shared<const Source>(Source{file, base_dir});
  YAML::Node root = load_text(yaml, file);
  auto impl = std::make_shared<const Node::Impl>(Node::Impl{std::move(root), "", src, 1});
  return Document(std::move(src), std::move(impl));
}

Document Document::load(const std::string& path) { return parse(read_file(path), path, dir_of(path)); }

Node Document::root() const { return Node(root_); }

Node Document::top(const std::string& expected) const {
  const Node c = root();
  const std::vector<KeyRef> keys = c.keys();
  if (keys.size() != 1) c.fail("a " + expected + " file holds exactly one top-level key '" + expected + "'");
  if (keys.front().name != expected)
    throw ConfigError(src_->file, keys.front().line, keys.front().name,
                      "unexpected top-level key; this file must be a '" + expected + "' file");
  return c.at(expected);
}

std::string dir_of(const std::string& path) {
  const fs::path p = fs::path(path).parent_path();
  return p.empty() ? std::string(".") : p.string();
}

}  // namespace fdi::config
