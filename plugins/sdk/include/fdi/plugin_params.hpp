#pragma once
// Part of the plugin SDK (installed as <fdi/plugin_params.hpp>): typed access to a strategy's
// flattened config subtree (fdi_group_info.params), with errors that name the setting, so that
// the host points at that setting's line in the user's file.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <set>
#include <string>

#include "fdi/plugin_sdk.h"

namespace fdi_sdk {

class Params {
 public:
  explicit Params(const fdi_group_info& g) : g_(g) {}
  /// The value of setting `key`, or nullptr.
  const char* find(const std::string& key) const {
    for (size_t i = 0; i < g_.n_params; ++i)
      if (key == g_.params[i].key) return g_.params[i].value;
    return nullptr;
  }
  /// A number in [lo, hi] into out (unchanged when the key is absent and not required).
  Error number(const std::string& key, double& out, double lo, double hi, bool required = true) const {
    const char* v = find(key);
    if (!v) return required ? setting_error(key, "missing required setting") : ok();
    char* end = nullptr;
    const double x = std::strtod(v, &end);
    if (end == v || *end != '\0' || !std::isfinite(x)) return setting_error(key, std::string("expected a number, got '") + v + "'");
    if (x < lo || x > hi) return setting_error(key, "must be between " + fmt(lo) + " and " + fmt(hi) + ", got " + v);
    out = x;
    return ok();
  }
  /// One of a setting's words: index is its position in `options` (unchanged when the key is
  /// absent, so it holds the default).
  Error choice(const std::string& key, std::initializer_list<const char*> options, int& index) const {
    const char* v = find(key);
    if (!v) return ok();
    int i = 0;
    std::string expected;
    for (const char* o : options) {
      if (std::string(v) == o) {
        index = i;
        return ok();
      }
      expected += (i ? " or " : "") + std::string(o);
      ++i;
    }
    return setting_error(key, "expected " + expected + ", got '" + v + "'");
  }
  /// An unknown setting, or one given twice (the first would win silently otherwise).
  Error unknown_keys(const std::set<std::string>& allowed) const {
    std::set<std::string> seen;
    for (size_t i = 0; i < g_.n_params; ++i) {
      const std::string k = g_.params[i].key;
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        return setting_error(k, "unknown setting (this strategy takes " + list + ")");
      }
      if (!seen.insert(k).second) return setting_error(k, "given twice");
    }
    return ok();
  }

 private:
  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }
  const fdi_group_info& g_;
};

}  // namespace fdi_sdk
