/* The public C ABI for isolation-strategy plugins (installed as <fdi/plugin_sdk.h>; CMake:
 * find_package(fdi) then fdi_add_strategy_plugin(), see examples/strategy_plugin/).
 *
 * A plugin is a shared library built with hidden symbols that exports one function,
 * fdi_plugin_entry(), returning a descriptor: ABI version, strategy name, create/destroy, and
 * the strategy interface (initialize / evaluate / reset). The host loads it with
 * dlopen(RTLD_NOW | RTLD_LOCAL), checks the ABI, and keeps the library loaded while any strategy
 * instance lives. Nothing but plain C data crosses the boundary: no exceptions, no C++ types, no
 * allocation owned by the other side.
 *
 * Versions. A major version changes the layout; a minor version only appends fields at the end
 * of a struct, so plugins built against an older minor keep loading. Every struct exchanged
 * carries its size as its first field (the descriptor: right after abi_major, which comes first
 * in every major so that any plugin can be told its major is wrong):
 *   - structs the host fills (fdi_group_info, fdi_epoch, fdi_decision before evaluate,
 *     fdi_error): struct_size is the host's sizeof. A plugin reads or writes a field only when
 *     it lies inside struct_size (FDI_HAS_FIELD); a field the host does not have is "absent",
 *     and every field appended in a minor version means "not given" when zero.
 *   - the descriptor the plugin returns: struct_size is the plugin's sizeof; the host reads only
 *     the fields inside it and refuses a descriptor shorter than the 4.0 layout.
 * The C++ helper FDI_DEFINE_PLUGIN below does all of this: the class sees full-size structs
 * whose absent fields are zero, and only the fields the host has are written back.
 *
 * Units are in names: *_deg_s is the measured quantity's unit (deg/s for gyros; the same code
 * works for accelerometers in m/s^2: fdi_group_info.unit says which).
 *
 * History: 1-3 had no struct sizes (every additive change was a new major); 4.0 sized every
 * struct and returns errors as key + message; 4.1 appended fdi_group_info.group_name and .unit;
 * 4.2 appended groups of 3-axis units (fdi_group_info.n_units, channel_unit, channel_axis), a
 * decision that commits several channels at once (a unit) and carries the strategy's own fused
 * estimate, and the optional report() of a strategy's calibration estimates.
 */
#ifndef FDI_PLUGIN_SDK_H
#define FDI_PLUGIN_SDK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FDI_PLUGIN_ABI_MAJOR 4u
#define FDI_PLUGIN_ABI_MINOR 2u
#define FDI_PLUGIN_ENTRY_SYMBOL "fdi_plugin_entry"
#if defined(__GNUC__)
#define FDI_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define FDI_PLUGIN_EXPORT
#endif

/* Whether `field` of the struct `type` that `ptr` points at lies inside ptr->struct_size. */
#ifdef __cplusplus
#define FDI_HAS_FIELD(ptr, type, field) \
  (static_cast<size_t>((ptr)->struct_size) >= offsetof(type, field) + sizeof(static_cast<type*>(nullptr)->field))
#else
#define FDI_HAS_FIELD(ptr, type, field) \
  ((size_t)(ptr)->struct_size >= offsetof(type, field) + sizeof(((type*)0)->field))
#endif

/* One scalar of the strategy's YAML config subtree, flattened: "kappa" -> "10",
 * "cluster.k_neighbors" -> "6". Strings stay valid during initialize() only. */
typedef struct fdi_param {
  const char* key;
  const char* value;
} fdi_param;

/* What a strategy is told about its group, once, in initialize(). Arrays and strings stay
 * valid during initialize() only: copy what you keep. */
typedef struct fdi_group_info {
  uint32_t struct_size;                   /* the host's sizeof(fdi_group_info) */
  uint32_t n_main;                        /* main channels (4, or 5 for five_principal) */
  const double* h_main;                   /* n_main x 3 direction cosines, row-major */
  uint32_t n_helper;                      /* helper channels: 0, 1 (aux sensor) or N (cluster) */
  const double* helper_axis;              /* 3 direction cosines shared by all helpers, or NULL */
  const double* main_noise_sigma_deg_s;   /* n_main white-noise sigmas per sample */
  double helper_noise_sigma_deg_s;        /* per helper sample */
  double sample_rate_hz;
  double tau_deg_s;                       /* the group's detection tolerance */
  size_t n_params;
  const fdi_param* params;
  /* 4.1 */
  const char* group_name;                 /* the group's name (for messages), or NULL */
  const char* unit;                       /* "deg_s" (gyros) or "m_s2" (accelerometers), or NULL */
  /* 4.2: groups of 3-axis units (a MEMS IMU's triad). Channels are the single-axis sensors
   * first, then each unit's x, y, z; h_main holds every channel's axis in the body frame. */
  uint32_t n_units;                       /* 3-axis units (0: single-axis sensors only) */
  const int32_t* channel_unit;            /* n_main: the channel's unit (0-based), or -1; NULL if n_units = 0 */
  const int32_t* channel_axis;            /* n_main: 0, 1, 2 (x, y, z of its unit), or -1 */
} fdi_group_info;

/* One epoch of filtered measurements, given to evaluate(). */
typedef struct fdi_epoch {
  uint32_t struct_size;            /* the host's sizeof(fdi_epoch) */
  uint64_t k;                      /* epoch index (time = k / sample_rate_hz) */
  const double* main_deg_s;        /* n_main filtered main measurements */
  const uint8_t* main_active;      /* n_main flags: 1 in use, 0 already isolated */
  const double* helper_deg_s;      /* n_helper filtered helper measurements (NULL if none) */
  uint8_t fault_detected;          /* detection has fired (latched until reset) */
  double detection_statistic_deg_s;
  /* The same epoch before filtering (white noise as the sensor specs state it), for
   * strategies whose statistics assume it; same flags as above. NULL if unavailable. */
  const double* main_raw_deg_s;
  const double* helper_raw_deg_s;
} fdi_epoch;

/* fdi_fault_estimate.fault_class */
#define FDI_FAULT_NONE 0u
#define FDI_FAULT_STEP 1u
#define FDI_FAULT_RAMP 2u
#define FDI_FAULT_STUCK 3u
#define FDI_FAULT_SPIKE 4u
#define FDI_FAULT_NOISE_INCREASE 5u

/* A strategy's estimate of a fault, for any strategy that makes one (published in health).
 * The host sets channel and onset_k to -1 and the rest to 0 before each evaluate(). */
typedef struct fdi_fault_estimate {
  int32_t channel;              /* channel the estimate is about (the most likely culprit), -1 none */
  uint32_t fault_class;         /* FDI_FAULT_* */
  int64_t onset_k;              /* epoch of the estimated onset, -1 unknown */
  double magnitude_deg_s;       /* step: size; ramp: size now; noise: added sigma */
  double slope_deg_s2;          /* FDI_FAULT_RAMP: growth per second (unit of the channel / s) */
} fdi_fault_estimate;

#define FDI_DECISION_HELPER_FAULT 0x1u /* the strategy believes the helper itself is faulty */
/* helper_good_mask lists the cluster members the strategy still uses; a member whose bit is
 * clear was found faulty and excluded for good (without it, the mask is per-epoch validation) */
#define FDI_DECISION_MEMBERS_EXCLUDED 0x2u

/* The strategy's answer for one epoch. Channel numbers: 0 .. n_main-1 are mains, n_main is
 * the helper (aux sensor or cluster). The host fills the defaults (accused, isolated -1, the
 * fault estimate as above, the rest 0) and struct_size before each evaluate(). */
typedef struct fdi_decision {
  uint32_t struct_size;        /* the host's sizeof(fdi_decision) */
  int32_t accused;             /* sole accused channel this epoch, or -1 */
  int32_t isolated;            /* channel committed as faulty this epoch, or -1 */
  uint32_t confirmations;      /* consecutive epochs the current accused has been sole accused */
  double confidence;           /* 0 .. 1: confirmations / required, or the strategy's own */
  uint64_t helper_good_mask;   /* cluster: bit i set = member i validated this epoch */
  double helper_value_deg_s;   /* the 5th measurement the strategy used */
  uint32_t flags;              /* FDI_DECISION_* */
  /* Only strategies with FDI_CAP_OWNS_DETECTION fill these; the host then uses them instead
   * of its own detection test. Units: the statistic and threshold are the strategy's own
   * (e.g. a chi-square value). */
  uint8_t fault_detected;      /* the strategy's detection test fires this epoch */
  double detection_statistic;
  double detection_threshold;
  fdi_fault_estimate fault;
  /* 4.2 */
  uint64_t isolated_mask;      /* channels committed together this epoch (a unit's axes); 0 = only
                                * `isolated`, which must then be the lowest channel of the mask */
  uint8_t has_estimate;        /* 1: estimate_deg_s is the strategy's fused rate (its calibrated */
  double estimate_deg_s[3];    /*    channels): the host reports it instead of its least squares */
} fdi_decision;

/* Why initialize() or evaluate() failed. The host sets struct_size and empties both strings. */
#define FDI_ERROR_KEY_SIZE 128u
#define FDI_ERROR_MESSAGE_SIZE 512u
typedef struct fdi_error {
  uint32_t struct_size;
  char key[FDI_ERROR_KEY_SIZE];          /* the setting the error is about ("k_neighbors"), or "" */
  char message[FDI_ERROR_MESSAGE_SIZE];  /* what is wrong, without the key */
} fdi_error;

/* 4.2: what report() writes: the strategy's calibration estimates, each with its 1-sigma
 * uncertainty (0: not known). Names say the unit: "time_offset_s", "bias_deg_s",
 * "noise_sigma_deg_s", "scale_error", "misalignment_rad", ... */
#define FDI_REPORT_NAME_SIZE 32u
typedef struct fdi_report_entry {
  char name[FDI_REPORT_NAME_SIZE];
  int32_t unit;     /* the unit it is about, or -1 */
  int32_t channel;  /* the channel it is about, or -1 */
  double value;
  double sigma;
} fdi_report_entry;
#define FDI_CALIBRATION_NONE 0u
#define FDI_CALIBRATION_CALIBRATING 1u /* collecting healthy data before the first test */
#define FDI_CALIBRATION_TRACKING 2u    /* calibrated; following slow changes while healthy */
#define FDI_CALIBRATION_FROZEN 3u      /* a fault is detected or isolated: estimates held */
typedef struct fdi_report {
  uint32_t struct_size;       /* the host's sizeof(fdi_report) */
  uint32_t state;             /* FDI_CALIBRATION_* */
  uint32_t capacity;          /* entries the host's array holds */
  uint32_t count;             /* entries written (<= capacity) */
  fdi_report_entry* entries;
} fdi_report;

/* fdi_plugin_descriptor.capabilities bits */
#define FDI_CAP_OWNS_DETECTION 0x1u /* evaluate() runs every epoch and decides detection too */

typedef struct fdi_strategy fdi_strategy; /* opaque, owned by the plugin */

typedef struct fdi_plugin_descriptor {
  uint32_t abi_major;   /* FDI_PLUGIN_ABI_MAJOR the plugin was built with: first in every major */
  uint32_t struct_size; /* sizeof(fdi_plugin_descriptor) the plugin was built with */
  uint32_t abi_minor;   /* FDI_PLUGIN_ABI_MINOR the plugin was built with */
  uint32_t capabilities;               /* FDI_CAP_* */
  const char* name;     /* strategy name, e.g. "aux_sensor" */
  fdi_strategy* (*create)(void);       /* NULL on failure */
  void (*destroy)(fdi_strategy*);
  /* 0 on success; otherwise what is wrong goes into err (key: the setting it is about, if any;
   * the host then points at that setting's line in the config file). */
  int (*initialize)(fdi_strategy*, const fdi_group_info* group, fdi_error* err);
  /* 0 on success; otherwise the host disables the strategy and reports err. */
  int (*evaluate)(fdi_strategy*, const fdi_epoch* epoch, fdi_decision* out, fdi_error* err);
  void (*reset)(fdi_strategy*);        /* forget all history (new run) */
  /* 4.2, optional (NULL): the strategy's calibration estimates now; 0 on success. The host
   * calls it at a low rate (not per epoch), never during evaluate(). */
  int (*report)(fdi_strategy*, fdi_report* out);
} fdi_plugin_descriptor;

/* The size of the 4.0 descriptor: the smallest the host accepts. */
#define FDI_DESCRIPTOR_MIN_SIZE (offsetof(fdi_plugin_descriptor, reset) + sizeof(void (*)(fdi_strategy*)))

/* The single exported symbol of a plugin. */
FDI_PLUGIN_EXPORT const fdi_plugin_descriptor* fdi_plugin_entry(void);

#ifdef __cplusplus
} /* extern "C" */

/* C++ convenience: write a class with
 *   fdi_sdk::Error initialize(const fdi_group_info&);  // fdi_sdk::ok() on success
 *   void evaluate(const fdi_epoch&, fdi_decision&);     // may throw: reported, never crosses
 *   void reset();
 *   void report(fdi_report&);   // optional (4.2): fdi_sdk::add_entry() per estimate
 * and put FDI_DEFINE_PLUGIN(MyClass, "my_name") in one .cpp file. <fdi/plugin_params.hpp> reads
 * the settings with errors that name the key. */
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <type_traits>
#include <utility>

namespace fdi_sdk {

/// What initialize() returns: empty message = success; key = the setting it is about, or "".
struct Error {
  std::string key;
  std::string message;
  bool failed() const { return !message.empty(); }
};
inline Error ok() { return {}; }
inline Error setting_error(std::string key, std::string message) { return {std::move(key), std::move(message)}; }
inline Error error(std::string message) { return {std::string(), std::move(message)}; }

namespace detail {
inline void write(fdi_error* err, const std::string& key, const std::string& message) {
  if (!err) return;
  if (FDI_HAS_FIELD(err, fdi_error, key)) std::snprintf(err->key, sizeof err->key, "%s", key.c_str());
  if (FDI_HAS_FIELD(err, fdi_error, message)) std::snprintf(err->message, sizeof err->message, "%s", message.c_str());
}
/// A full-size copy of a host struct: the fields the host has, the rest zero.
template <typename T>
T widen(const T* in) {
  T out;
  std::memset(&out, 0, sizeof out);
  if (in) std::memcpy(&out, in, std::min<size_t>(in->struct_size, sizeof out));
  out.struct_size = sizeof out;
  return out;
}
/// Writes back only the fields the host's struct has.
template <typename T>
void narrow(const T& full, T* out) {
  const uint32_t host_size = out->struct_size;
  std::memcpy(out, &full, std::min<size_t>(host_size, sizeof full));
  out->struct_size = host_size;
}
/// report() for a class with `void report(fdi_report&)`, else a null pointer.
template <typename C, typename = void>
struct has_report : std::false_type {};
template <typename C>
struct has_report<C, decltype(std::declval<C&>().report(std::declval<fdi_report&>()))> : std::true_type {};
template <typename C>
int call_report(fdi_strategy* s, fdi_report* out) {
  try {
    if (!out || !FDI_HAS_FIELD(out, fdi_report, entries)) return 1;
    out->count = 0;
    reinterpret_cast<C*>(s)->report(*out);
    if (out->count > out->capacity) out->count = out->capacity;
    return 0;
  } catch (...) {
    return 1;
  }
}
template <typename C>
constexpr int (*report_fn())(fdi_strategy*, fdi_report*) {
  if constexpr (has_report<C>::value) return &call_report<C>;
  else return nullptr;
}
}  // namespace detail

/// Appends one entry to a report (ignored when the host's array is full).
inline void add_entry(fdi_report& r, const char* name, int unit, int channel, double value, double sigma) {
  if (r.count >= r.capacity || !r.entries) return;
  fdi_report_entry& e = r.entries[r.count++];
  std::snprintf(e.name, sizeof e.name, "%s", name);
  e.unit = unit;
  e.channel = channel;
  e.value = value;
  e.sigma = sigma;
}
}  // namespace fdi_sdk

#define FDI_DEFINE_PLUGIN(Class, NameLiteral) FDI_DEFINE_PLUGIN_WITH_CAPS(Class, NameLiteral, 0u)
#define FDI_DEFINE_PLUGIN_WITH_CAPS(Class, NameLiteral, Caps)                                        \
  extern "C" {                                                                                       \
  static fdi_strategy* fdi_create_(void) {                                                          \
    try {                                                                                            \
      return reinterpret_cast<fdi_strategy*>(new Class());                                          \
    } catch (...) {                                                                                  \
      return nullptr;                                                                                \
    }                                                                                                \
  }                                                                                                  \
  static void fdi_destroy_(fdi_strategy* s) { delete reinterpret_cast<Class*>(s); }                 \
  static int fdi_initialize_(fdi_strategy* s, const fdi_group_info* g, fdi_error* err) {            \
    try {                                                                                            \
      const fdi_group_info full = fdi_sdk::detail::widen(g);                                         \
      const fdi_sdk::Error e = reinterpret_cast<Class*>(s)->initialize(full);                       \
      if (!e.failed()) return 0;                                                                     \
      fdi_sdk::detail::write(err, e.key, e.message);                                                 \
    } catch (const std::exception& ex) {                                                             \
      fdi_sdk::detail::write(err, "", ex.what());                                                    \
    } catch (...) {                                                                                  \
      fdi_sdk::detail::write(err, "", "unknown exception in initialize");                           \
    }                                                                                                \
    return 1;                                                                                        \
  }                                                                                                  \
  static int fdi_evaluate_(fdi_strategy* s, const fdi_epoch* e, fdi_decision* d, fdi_error* err) {  \
    try {                                                                                            \
      const fdi_epoch epoch = fdi_sdk::detail::widen(e);                                             \
      fdi_decision full = fdi_sdk::detail::widen(d);                                                 \
      reinterpret_cast<Class*>(s)->evaluate(epoch, full);                                           \
      fdi_sdk::detail::narrow(full, d);                                                              \
      return 0;                                                                                      \
    } catch (const std::exception& ex) {                                                             \
      fdi_sdk::detail::write(err, "", ex.what());                                                    \
    } catch (...) {                                                                                  \
      fdi_sdk::detail::write(err, "", "unknown exception in evaluate");                             \
    }                                                                                                \
    return 1;                                                                                        \
  }                                                                                                  \
  static void fdi_reset_(fdi_strategy* s) {                                                          \
    try {                                                                                            \
      reinterpret_cast<Class*>(s)->reset();                                                          \
    } catch (...) {                                                                                  \
    }                                                                                                \
  }                                                                                                  \
  FDI_PLUGIN_EXPORT const fdi_plugin_descriptor* fdi_plugin_entry(void) {                          \
    static const fdi_plugin_descriptor d = {FDI_PLUGIN_ABI_MAJOR, sizeof(fdi_plugin_descriptor),     \
                                            FDI_PLUGIN_ABI_MINOR, (Caps),                            \
                                            NameLiteral, fdi_create_, fdi_destroy_, fdi_initialize_, \
                                            fdi_evaluate_, fdi_reset_,                               \
                                            fdi_sdk::detail::report_fn<Class>()};                    \
    return &d;                                                                                       \
  }                                                                                                  \
  }

#endif /* __cplusplus */

#endif /* FDI_PLUGIN_SDK_H */
