// io/results.hpp — experiment results as a researcher uses them: tidy CSV (one row per agent,
// group and trial), a compact table for the terminal, and a gnuplot plot (PNG and SVG) of
// steps per trial on a log axis, one curve per agent and group, like the paper's figure 3; for
// tolman-honzik, errors per day on a linear axis like its fig. 1, and steps in NAME-steps.*.
// Also a run's trajectory (srse run --trajectory): the robot's poses as CSV and their plot over
// the map's walls.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "run/experiment.hpp"
#include "srse/world.hpp"

namespace srse {

/// The CSV header line (without newline).
extern const char* const kResultsCsvHeader;
/// The whole header of an experiment's CSV (without newline): kResultsCsvHeader, then four
/// summary columns of each of the world's `counters` (ExperimentResult::counters) but errors and
/// time_ms, which have theirs; on a world with routes a choice_ROUTE and an arrival_ROUTE column
/// per route; one per variant; and with --knowledge, knowledge_mean.
std::string results_csv_header(const std::vector<std::string>& counters, const std::vector<std::string>& routes,
                               const std::vector<std::string>& variants, bool knowledge);
std::string results_csv(const ExperimentResult& result);
/// One row per agent, group, animat and trial (srse experiment --per-animat, srse-experiment(1)):
/// agent, group, animat (from 0), trial, steps, reached (0 or 1), each of the world's counters
/// the experiment records (ExperimentResult::counters) at the trial's end, the route of the
/// first choice and the route of arrival (empty: none, or a world without routes), then the
/// variants; in the order of the summary's rows, animats within each group.
std::string per_animat_csv(const ExperimentResult& result);
/// The compact table: per agent, a row per trial with each group's mean steps and the share of
/// animats on the shortest route (tolman-honzik: mean errors and mean steps); then a block per
/// counter without a column there and, on a world with routes, the shares of first choices
/// and of arrivals by route.
std::string results_table(const ExperimentResult& result);
/// Throws std::runtime_error "plot: gnuplot: not found in PATH ..." unless an executable gnuplot
/// is on the PATH: checked before an experiment runs, not after.
void check_plotter();
/// The files write_results writes for experiment `name` in `dir` (the CSV first); `seconds`:
/// for a world that reports time_ms (ExperimentResult::has_seconds); `errors`: for an
/// experiment of errors per day (ExperimentConfig::errors_per_day, tolman-honzik).
std::vector<std::filesystem::path> results_files(const std::string& name,
                                                 const std::filesystem::path& dir, bool plot,
                                                 bool seconds = false, bool errors = false);
/// Writes DIR/NAME.csv, DIR/NAME.dat (gnuplot data), DIR/NAME.gp (a script that redraws the
/// plots on its own from the files beside it, io/scripts.hpp), and runs gnuplot for
/// DIR/NAME.png and DIR/NAME.svg (and, errors per day, DIR/NAME-steps.png and
/// DIR/NAME-steps.svg; for a world with time_ms, DIR/NAME-seconds.png and
/// DIR/NAME-seconds.svg): exactly results_files(). All are written under temporary names and
/// renamed together at the end, and the files of results_files(name, dir, true, true, true) that are
/// not written (the plots, without `plot`; the seconds plot, for a world without time_ms) are
/// removed in the same commit, so DIR holds either the old set or the complete new one, never
/// a plot that disagrees with the CSV. Returns the paths written. Throws std::runtime_error
/// when the directory cannot be created or written, or a file there is not a regular file;
/// when gnuplot fails, the CSV, data and script are still written (older images are removed)
/// and then it throws.
std::vector<std::filesystem::path> write_results(const ExperimentResult& result,
                                                 const std::filesystem::path& dir,
                                                 bool plot = true);

/// The header line of a trajectory CSV (srse-run(1), TRAJECTORY), without newline.
extern const char* const kTrajectoryCsvHeader;

/// A run's poses (World::poses(), ABI 5), one CSV row each, as `srse run --trajectory` collects
/// them after every reset() and act().
class Trajectory {
 public:
  /// `geometry` is the world's (metric); `title` the plot's.
  Trajectory(Geometry geometry, std::string title);
  /// One pose: of trial `trial`, its `step`-th response (0: the reset), the `tick`-th pose (from
  /// 0) that call reported.
  void add(std::uint64_t trial, std::uint64_t step, std::size_t tick, const Pose& pose);
  std::size_t size() const { return size_; }
  /// The CSV: the header line and a row per pose.
  std::string csv() const;
  /// A gnuplot script that draws the walls as filled boxes and each trial's path as a line,
  /// coloured by trial, over equal axis scales, the first pose marked "start" and the last
  /// "end". It reads the variables `data` (the CSV) and `png` (the image), whose defaults are
  /// the files named like `csv` and `png` beside the script. Throws ScriptTextError for a name
  /// with a newline (check_gnuplot_name refuses it before the run).
  std::string plot_script(const std::filesystem::path& csv, const std::filesystem::path& png) const;

 private:
  Geometry geometry_;
  std::string title_, rows_;
  std::size_t size_ = 0;
  std::uint64_t trials_ = 0;
  Pose first_, last_;
};

/// The files write_trajectory writes for `csv`: `csv` itself, and with `plot` its .gp script
/// and .png image, named like `csv` with ".csv" replaced (or, without it, appended to).
std::vector<std::filesystem::path> trajectory_files(const std::filesystem::path& csv, bool plot);
/// Writes trajectory_files() under temporary names and renames them together at the end, the
/// image drawn by gnuplot; without `plot`, an older script and image beside the CSV are
/// removed in the same commit. Throws std::runtime_error when a file cannot be written; when
/// gnuplot fails, the CSV and the script are still written (an older image is removed) and
/// then it throws "plot: ...".
std::vector<std::filesystem::path> write_trajectory(const Trajectory& trajectory,
                                                    const std::filesystem::path& csv, bool plot);

/// The files a sweep's results are: DIR/sweep.csv, and with `plot` sweep.dat, sweep.gp,
/// sweep.png and sweep.svg (srse-sweep(1), OUTPUT).
std::vector<std::filesystem::path> sweep_files(const std::filesystem::path& dir, bool plot);
/// The plot of a sweep's CSV (srse sweep and srse merge): for every series (agent and group),
/// the mean steps of each point's last trial against the point, labelled with the axes'
/// values. `data` receives the gnuplot data (one block per series); the script is returned. It
/// finds its files beside itself (io/scripts.hpp), so the bytes do not depend on where it was
/// written. Throws std::runtime_error "plot: ..." for a CSV that is not a sweep's.
std::string sweep_plot(const std::string& csv, std::string& data);
/// Writes a sweep's CSV (and plots) to DIR: what both `srse sweep` and `srse merge` write, all
/// renamed together at the end; without `plot`, older plots there are removed in the same
/// commit. Returns sweep_files(dir, plot).
std::vector<std::filesystem::path> write_sweep(const std::string& csv, const std::filesystem::path& dir,
                                               bool plot);

}  // namespace srse
