#pragma once
// The DDS tools' shared command-line pieces on top of fdi/cli.hpp (whose whole_number and
// positive_number they use): the --domain option and the one rule for the domain id.
#include <cstdlib>
#include <string>

#include "fdi/cli.hpp"

namespace fdi::dds {

using cli::positive_number;
using cli::whole_number;

/// The variable a DDS tool's domain id comes from when --domain is not given.
inline constexpr const char* kDomainEnv = "FDI_DOMAIN_ID";

/// --domain N, a DDS domain id 0..232. A tool that follows the rule below leaves `domain` at -1,
/// passes it to resolve_domain, and keeps the default description (the service says its config).
inline CLI::Option* add_domain_option(CLI::App& app, int& domain,
                                      const std::string& description = "DDS domain id 0..232 (default: $FDI_DOMAIN_ID, else 0)") {
  return app.add_option("--domain", domain, description)
      ->type_name("N")
      ->transform(whole_number(0, 232, "a DDS domain id from 0 to 232"));
}

/// The one rule for every DDS tool's domain id: --domain (domain_arg, -1 when not given), else
/// FDI_DOMAIN_ID, else `fallback` (the config's domain_id where the tool has one, else 0).
/// FDI_DOMAIN_ID is read only when it is used; one that is not a whole number 0..232 is a
/// SetupError (exit 2, one line naming the variable).
inline int resolve_domain(int domain_arg, int fallback = 0) {
  if (domain_arg >= 0) return domain_arg;
  const char* env = std::getenv(kDomainEnv);
  if (env == nullptr || *env == '\0') return fallback;  // unset, or set to nothing
  std::string v = env;
  const std::string why = whole_number(0, 232, "a DDS domain id from 0 to 232")(v);
  if (!why.empty()) throw SetupError(std::string(kDomainEnv) + ": " + why);
  return std::stoi(v);
}

/// --security FILE: DDS Security's files for this process (a YAML file with a `security:`
/// mapping, docs/security.md; scripts/make-pki.sh writes one per role).
inline CLI::Option* add_security_option(CLI::App& app, std::string& path) {
  return app.add_option("--security", path,
                        "switch DDS Security on with the files this YAML file's `security:` names\n"
                        "(identity CA, certificate, private key, permissions CA, governance, permissions;\n"
                        "scripts/make-pki.sh makes a set per role; docs/security.md)")
      ->type_name("FILE")
      ->check(CLI::ExistingFile);
}

}  // namespace fdi::dds
