#pragma once
// The DDS tools' shared command-line pieces on top of fdi/cli.hpp (whose whole_number and
// positive_number they use): the --domain option.
#include <string>

#include "fdi/cli.hpp"

namespace fdi::dds {

using cli::positive_number;
using cli::whole_number;

/// --domain N, a DDS domain id 0..232.
inline CLI::Option* add_domain_option(CLI::App& app, int& domain, const std::string& description) {
  return app.add_option("--domain", domain, description)
      ->type_name("N")
      ->transform(whole_number(0, 232, "a DDS domain id from 0 to 232"));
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
