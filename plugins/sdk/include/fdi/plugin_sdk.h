/* The one public header for isolation-strategy plugin authors.
 *
 * A plugin is a shared library built with hidden symbols that exports one function,
 * fdi_plugin_entry(), returning a descriptor: ABI major version, struct size, strategy name,
 * create/destroy, and the strategy interface (initialize / evaluate / reset). The host loads
 * it with dlopen(RTLD_NOW | RTLD_LOCAL), checks abi_major and struct_size, and keeps the
 * library loaded while any strategy instance lives. Nothing but plain C data crosses the
 * boundary: no exceptions, no C++ types, no allocation owned by the other side.
 *
 * Units are in names: *_deg_s is the measured quantity's unit (deg/s for gyros; the same code
 * works for accelerometers in m/s^2).
 */
#ifndef FDI_PLUGIN_SDK_H
#define FDI_PLUGIN_SDK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 2: the descriptor gained `capabilities`, the decision the detection fields.
 * 3: the decision gained the fault estimate (channel, class, onset, slope). */
#define FDI_PLUGIN_ABI_MAJOR 3u
#define FDI_PLUGIN_ENTRY_SYMBOL "fdi_plugin_entry"
#if defined(__GNUC__)
#define FDI_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define FDI_PLUGIN_EXPORT
#endif

/* One scalar of the strategy's YAML config subtree, flattened: "kappa" -> "10",
 * "cluster.k_neighbors" -> "6". Strings stay valid during initialize() only. */
typedef struct fdi_param {
  const char* key;
  const char* value;
} fdi_param;

/* What a strategy is told about its group, once, in initialize(). Arrays stay valid during
 * initialize() only: copy what you keep. */
typedef struct fdi_group_info {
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
} fdi_group_info;

/* One epoch of filtered measurements, given to evaluate(). */
typedef struct fdi_epoch {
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

#define FDI_DECISION_HELPER_FAULT 0x1u /* the strategy believes the helper itself is faulty */
/* helper_good_mask lists the cluster members the strategy still uses; a member whose bit is
 * clear was found faulty and excluded for good (without it, the mask is per-epoch validation) */
#define FDI_DECISION_MEMBERS_EXCLUDED 0x2u

/* The strategy's answer for one epoch. Channel numbers: 0 .. n_main-1 are mains, n_main is
 * the helper (aux sensor or cluster). */
typedef struct fdi_decision {
  int32_t accused;             /* sole accused channel this epoch, or -1 */
  int32_t isolated;            /* channel committed as faulty this epoch, or -1 */
  uint32_t confirmations;      /* consecutive epochs the current accused has been sole accused */
  double confidence;           /* 0 .. 1: confirmations / required, or the strategy's own */
  uint64_t helper_good_mask;   /* cluster: bit i set = member i validated this epoch */
  double helper_value_deg_s;   /* the 5th measurement the strategy used */
  uint32_t flags;              /* FDI_DECISION_* */
  /* Only strategies with FDI_CAP_OWNS_DETECTION fill these; the host then uses them instead
   * of its own detection test. Units: the statistic and threshold are the strategy's own
   * (e.g. a chi-square value); the magnitude is in the accused channel's unit. */
  uint8_t fault_detected;      /* the strategy's detection test fires this epoch */
  double detection_statistic;
  double detection_threshold;
  double fault_magnitude_deg_s; /* estimated size of the fault of fault_channel (or accused) */
  /* The fault estimate (ABI 3), for any strategy that makes one: the host sets fault_channel
   * and fault_onset_k to -1 and the rest to 0 before each evaluate(). */
  int32_t fault_channel;        /* channel the estimate is about (the most likely culprit) */
  uint32_t fault_class;         /* FDI_FAULT_* */
  int64_t fault_onset_k;        /* epoch of the estimated onset */
  double fault_slope_deg_s2;    /* FDI_FAULT_RAMP: growth per second (unit of the channel / s) */
} fdi_decision;

/* fdi_decision.fault_class */
#define FDI_FAULT_NONE 0u
#define FDI_FAULT_STEP 1u
#define FDI_FAULT_RAMP 2u
#define FDI_FAULT_STUCK 3u
#define FDI_FAULT_SPIKE 4u
#define FDI_FAULT_NOISE_INCREASE 5u

/* fdi_plugin_descriptor.capabilities bits */
#define FDI_CAP_OWNS_DETECTION 0x1u /* evaluate() runs every epoch and decides detection too */

typedef struct fdi_strategy fdi_strategy; /* opaque, owned by the plugin */

typedef struct fdi_plugin_descriptor {
  uint32_t abi_major;   /* FDI_PLUGIN_ABI_MAJOR the plugin was built with */
  uint32_t struct_size; /* sizeof(fdi_plugin_descriptor) the plugin was built with */
  const char* name;     /* strategy name, e.g. "aux_sensor" */
  fdi_strategy* (*create)(void);       /* NULL on failure */
  void (*destroy)(fdi_strategy*);
  /* 0 on success; otherwise a message naming the offending key goes into err. Start it with
   * "key 'name': " and the host's config check points at that key's line. */
  int (*initialize)(fdi_strategy*, const fdi_group_info* group, char* err, size_t err_size);
  /* 0 on success; otherwise the host disables the strategy and reports err. */
  int (*evaluate)(fdi_strategy*, const fdi_epoch* epoch, fdi_decision* out, char* err, size_t err_size);
  void (*reset)(fdi_strategy*);        /* forget all history (new run) */
  uint32_t capabilities;               /* FDI_CAP_* */
} fdi_plugin_descriptor;

/* The single exported symbol of a plugin. */
FDI_PLUGIN_EXPORT const fdi_plugin_descriptor* fdi_plugin_entry(void);

#ifdef __cplusplus
} /* extern "C" */

/* C++ convenience: write a class with
 *   std::string initialize(const fdi_group_info&);   // "" on success, else the message
 *   void evaluate(const fdi_epoch&, fdi_decision&);   // may throw: reported, never crosses
 *   void reset();
 * and put FDI_DEFINE_PLUGIN(MyClass, "my_name") in one .cpp file. */
#include <cstdio>
#include <exception>
#include <new>
#include <string>

namespace fdi_sdk_detail {
inline void write_error(char* err, size_t size, const char* msg) {
  if (err && size) std::snprintf(err, size, "%s", msg);
}
}  // namespace fdi_sdk_detail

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
  static int fdi_initialize_(fdi_strategy* s, const fdi_group_info* g, char* err, size_t n) {       \
    try {                                                                                            \
      const std::string msg = reinterpret_cast<Class*>(s)->initialize(*g);                         \
      if (msg.empty()) return 0;                                                                     \
      fdi_sdk_detail::write_error(err, n, msg.c_str());                                              \
    } catch (const std::exception& e) {                                                              \
      fdi_sdk_detail::write_error(err, n, e.what());                                                 \
    } catch (...) {                                                                                  \
      fdi_sdk_detail::write_error(err, n, "unknown exception in initialize");                       \
    }                                                                                                \
    return 1;                                                                                        \
  }                                                                                                  \
  static int fdi_evaluate_(fdi_strategy* s, const fdi_epoch* e, fdi_decision* d, char* err, size_t n) { \
    try {                                                                                            \
      reinterpret_cast<Class*>(s)->evaluate(*e, *d);                                                \
      return 0;                                                                                      \
    } catch (const std::exception& ex) {                                                             \
      fdi_sdk_detail::write_error(err, n, ex.what());                                                \
    } catch (...) {                                                                                  \
      fdi_sdk_detail::write_error(err, n, "unknown exception in evaluate");                         \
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
    static const fdi_plugin_descriptor d = {FDI_PLUGIN_ABI_MAJOR, sizeof(fdi_plugin_descriptor), NameLiteral, \
                                            fdi_create_, fdi_destroy_, fdi_initialize_, fdi_evaluate_, fdi_reset_, \
                                            (Caps)};                                                 \
    return &d;                                                                                       \
  }                                                                                                  \
  }

#endif /* __cplusplus */

#endif /* FDI_PLUGIN_SDK_H */
