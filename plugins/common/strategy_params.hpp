#pragma once
// Internal helpers shared by this project's own plugins (not part of the SDK): typed access
// to the flattened config subtree, with messages that name the key.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <set>
#include <string>

#include "fdi/plugin_sdk.h"

namespace fdi_plugins {

class Params {
 public:
  explicit Params(const fdi_group_info& g) : g_(g) {}
  const char* find(const std::string& key) const {
    for (size_t i = 0; i < g_.n_params; ++i)
      if (key == g_.params[i].key) return g_.params[i].value;
    return nullptr;
  }
  /// Empty string when fine, else the message.
  std::string number(const std::string& key, double& out, double lo, double hi, bool required = true) const {
    const char* v = find(key);
    if (!v) return required ? "missing required key '" + key + "'" : "";
    char* end = nullptr;
    const double x = std::strtod(v, &end);
    if (end == v || *end != '\0' || !std::isfinite(x)) return "key '" + key + "': expected a number, got '" + v + "'";
    if (x < lo || x > hi) return "key '" + key + "': must be between " + fmt(lo) + " and " + fmt(hi) + ", got " + v;
    out = x;
    return "";
  }
  /// One of a setting's words: index is its position in `options` (unchanged when the key is
  /// absent, so it holds the default). Empty string when fine, else the message.
  std::string choice(const std::string& key, std::initializer_list<const char*> options, int& index) const {
    const char* v = find(key);
    if (!v) return "";
    int i = 0;
    std::string expected;
    for (const char* o : options) {
      if (std::string(v) == o) {
        index = i;
        return "";
      }
      expected += (i ? " or " : "") + std::string(o);
      ++i;
    }
    return "key '" + key + "': expected " + expected + ", got '" + v + "'";
  }
  /// An unknown key, or a key given twice (the first would win silently otherwise).
  std::string unknown_keys(const std::set<std::string>& allowed) const {
    std::set<std::string> seen;
    for (size_t i = 0; i < g_.n_params; ++i) {
      const std::string k = g_.params[i].key;
      if (!allowed.count(k)) return "unknown key '" + k + "'";
      if (!seen.insert(k).second) return "key '" + k + "': given twice";
    }
    return "";
  }

 private:
  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }
  const fdi_group_info& g_;
};

}  // namespace fdi_plugins
