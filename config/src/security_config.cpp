#include "fdi/config/security_config.hpp"

#include <fstream>

namespace fdi::config {

namespace {
std::string existing_file(const Node& parent, const char* key) {
  const Node n = parent.at(key);
  const std::string path = n.resolve(n.text());
  if (!std::ifstream(path).good()) n.fail("cannot read '" + path + "'");
  return path;
}
}  // namespace

SecurityConfig security_from(const Node& n) {
  n.require_map();
  n.allow_only({"identity_ca", "certificate", "private_key", "permissions_ca", "governance", "permissions"});
  SecurityConfig s;
  s.identity_ca = existing_file(n, "identity_ca");
  s.certificate = existing_file(n, "certificate");
  s.private_key = existing_file(n, "private_key");
  s.permissions_ca = existing_file(n, "permissions_ca");
  s.governance = existing_file(n, "governance");
  s.permissions = existing_file(n, "permissions");
  s.source = n.source().file + ":" + std::to_string(n.line());
  return s;
}

SecurityConfig security_value(const Node& n) {
  if (auto file = n.file_reference("security")) return load_security(*file);
  return security_from(n);
}

SecurityConfig load_security(const std::string& path) { return security_from(Document::load(path).top("security")); }

}  // namespace fdi::config
