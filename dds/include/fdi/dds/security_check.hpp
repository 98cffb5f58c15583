#pragma once
// A start-up check of the six DDS Security files with OpenSSL, before Fast DDS sees them: Fast
// DDS refuses a bad set with pages of log lines and "cannot create participant"; this says in
// one line which file is wrong and why (docs/security.md, "Start-up errors").
#include <stdexcept>
#include <string>

#include "fdi/config/security_config.hpp"

namespace fdi::dds {

/// A security file that Fast DDS would refuse; what() is one line naming the file and the problem.
/// The mains map it to exit status 2 (a configuration error).
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Checks, for an enabled `security`: every file parses (PEM certificates and key, S/MIME
/// governance and permissions); the certificate is signed by the identity CA, is within its
/// validity and matches the private key; governance and permissions are signed by the
/// permissions CA; the permissions hold a grant for the certificate's subject name, valid now;
/// with a `domain` (>= 0), the governance has a rule for it and the grant allows it (Fast DDS
/// 2.9 creates the participant anyway and refuses each reader and writer, in many log lines).
/// Throws SecurityError on the first problem found; does nothing when security is off.
void check_security(const config::SecurityConfig& security, int domain = -1);

}  // namespace fdi::dds
