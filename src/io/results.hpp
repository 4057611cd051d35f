// io/results.hpp — experiment results as a researcher uses them: tidy CSV (one row per agent,
// group and trial), a compact table for the terminal, and a gnuplot plot (PNG and SVG) of
// steps per trial on a log axis, one curve per agent and group, like the paper's figure 3; for
// tolman-honzik, errors per day on a linear axis like its fig. 1, and steps in NAME-steps.*.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "run/experiment.hpp"

namespace srse {

/// The CSV header line (without newline).
extern const char* const kResultsCsvHeader;
std::string results_csv(const ExperimentResult& result);
/// The compact table: per agent, a row per trial with each group's mean steps and the share of
/// animats on the shortest route (tolman-honzik: mean errors and mean steps).
std::string results_table(const ExperimentResult& result);
/// Throws std::runtime_error "plot: gnuplot: not found in PATH ..." unless an executable gnuplot
/// is on the PATH: checked before an experiment runs, not after.
void check_plotter();
/// The files write_results writes for experiment `name` in `dir` (the CSV first).
std::vector<std::filesystem::path> results_files(const std::string& name,
                                                 const std::filesystem::path& dir, bool plot);
/// Writes DIR/NAME.csv, DIR/NAME.dat (gnuplot data), DIR/NAME.gp (a script that redraws the
/// plots on its own), and runs gnuplot for DIR/NAME.png and DIR/NAME.svg (and, tolman-honzik,
/// DIR/NAME-steps.png and DIR/NAME-steps.svg): exactly results_files(). All are written under
/// temporary names and renamed together at the end, so DIR holds either the old set or the
/// complete new one. Returns the paths written. Throws std::runtime_error when the directory
/// cannot be created or written, or a file there is not a regular file; when gnuplot fails,
/// the CSV, data and script are still written (older images are removed) and then it throws.
std::vector<std::filesystem::path> write_results(const ExperimentResult& result,
                                                 const std::filesystem::path& dir,
                                                 bool plot = true);

}  // namespace srse
