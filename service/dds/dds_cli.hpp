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

}  // namespace fdi::dds
