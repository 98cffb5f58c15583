#pragma once
// The categories a sample can be rejected in, written once. Each is, by the same name, a
// SampleVerdict and a RejectCounters field (core/runtime), a field of the IDL's RejectCounts
// (idl/fdi.idl), a `verdict` label of the service's metrics, a word of its log lines and a
// field of fdi-monitor's JSON. X(name) once per category, in the order they are shown:
//   nan              the value is NaN
//   inf              the value is +-Inf
//   out_of_range     |value| beyond the channel's saturation range
//   duplicate        (channel, epoch) already received
//   out_of_order     the epoch was already processed, or lies implausibly far ahead
//   unknown_channel  a channel id not in the group
//   conflicting      (channel, epoch) already received from another source with another value
//                    (GroupMonitor's verdict: the aligner does not know sources)
// (The IDL's other counts, unknown_group, incomplete_epochs, queue_overrun and undecodable, are
// not verdicts on one sample of a known group: they are counted where they happen.)
#define FDI_SAMPLE_REJECT_CATEGORIES(X) \
  X(nan)                                \
  X(inf)                                \
  X(out_of_range)                       \
  X(duplicate)                          \
  X(out_of_order)                       \
  X(unknown_channel)                    \
  X(conflicting)
