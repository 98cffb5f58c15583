#pragma once
// gnuplot, run without a shell: the script goes to a private file passed as its one argument,
// the data inline as datablocks, so a file name reaches gnuplot only inside a quoted string.
#include <string>

namespace fdi::mc {

/// s as a gnuplot single-quoted string ('' for a quote; no escapes are read inside). Throws
/// std::invalid_argument on a control character (a newline would end the command).
std::string gnuplot_quote(const std::string& s);

/// An output path for 'set output', quoted and made absolute: gnuplot would expand a leading
/// '~' and run a leading '|' as a shell command. Throws std::invalid_argument as gnuplot_quote.
std::string gnuplot_output(const std::string& path);

/// Empty when gnuplot can write to path, else why not (for a usage error before a long run).
std::string gnuplot_output_problem(const std::string& path);

/// Runs gnuplot on the script (its stdout goes to our stderr, never into a CSV on stdout).
/// Throws std::runtime_error, naming what, when gnuplot is missing or fails.
void run_gnuplot(const std::string& script, const std::string& what);

}  // namespace fdi::mc
