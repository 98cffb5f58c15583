#pragma once
// The `security:` settings of a DDS process (fdi-service's config, or the file every DDS tool
// takes with --security): the six files of DDS Security's builtin plugins, as Fast DDS 2.9
// implements them (PKI-DH authentication, signed governance and permissions, AES-GCM-GMAC).
// docs/security.md says what each is; scripts/make-pki.sh makes a set per role.
#include <string>

#include "fdi/config/reader.hpp"

namespace fdi::config {

struct SecurityConfig {
  std::string identity_ca;     // CA certificate (PEM) that signed every participant's identity
  std::string certificate;     // this participant's identity certificate (PEM)
  std::string private_key;     // its private key (PEM)
  std::string permissions_ca;  // CA certificate (PEM) that signed governance and permissions
  std::string governance;      // signed governance document (S/MIME, .p7s)
  std::string permissions;     // this participant's signed permissions document (S/MIME, .p7s)
  std::string source;          // "file:line" of the security mapping, for errors
  bool enabled() const { return !certificate.empty(); }
};

/// A `security:` mapping with all six keys; paths resolve against its file's directory and
/// must name existing files (ConfigError with file:line and key otherwise).
SecurityConfig security_from(const Node& n);
/// A `security:` value that is either that mapping inline or the path of a file holding one
/// (a file whose single top-level key is `security`).
SecurityConfig security_value(const Node& n);
/// A file whose single top-level key is `security` (what --security FILE names).
SecurityConfig load_security(const std::string& path);

}  // namespace fdi::config
