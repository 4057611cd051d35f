#include "io/results.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <map>
#include <memory>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/scripts.hpp"
#include "run/sweep.hpp"

namespace srse {

namespace fs = std::filesystem;

const char* const kResultsCsvHeader =
    "experiment,agent,group,label,trial,rewarded,goal,animats,mean,median,ci95_low,ci95_high,"
    "p2_5,p97_5,optimal_fraction,reached_fraction,shortest_route,errors_mean,errors_median,"
    "errors_ci95_low,errors_ci95_high,seconds_mean,seconds_median,seconds_ci95_low,seconds_ci95_high";

namespace {

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string series_name(const ExperimentResult& r, std::size_t a, std::size_t g) {
  const std::string group = r.config.groups[g].shown_name(r.config.variants);
  return r.config.agents.size() > 1 ? std::string(agent_name(r.config.agents[a])) + " " + group
                                    : group;
}

// "mean,median,ci95_low,ci95_high" of a Spread, the median with `median_digits` decimals (a
// median of counts is a whole or a half number; of milliseconds in seconds, 4 decimals).
std::string spread_columns(const Spread& s, int median_digits) {
  return format("%.4f,%.*f,%.4f,%.4f", s.mean, median_digits, s.median, s.ci_low, s.ci_high);
}

// The indices in `counters` (ExperimentResult::counters) of the counters with columns of their
// own after the seconds': every one but errors and time_ms, which have theirs.
std::vector<std::size_t> own_counters(const std::vector<std::string>& counters) {
  std::vector<std::size_t> own;
  for (std::size_t k = 0; k < counters.size(); ++k)
    if (counters[k] != kErrorsCounter && counters[k] != kTimeCounter) own.push_back(k);
  return own;
}

// `value` with `decimals` in `width` characters, or "-" there for a measure its phase leaves out.
std::string cell(bool shown, int width, int decimals, double value) {
  return shown ? format("%*.*f", width, decimals, value) : format("%*s", width, "-");
}

// The shares of the animats by route as whole percentages, "40/35/25".
std::string route_shares(const std::vector<double>& shares) {
  std::string out;
  for (const double share : shares) out += (out.empty() ? "" : "/") + format("%.0f", 100 * share);
  return out;
}

// Runs gnuplot on the script pending[script] with the files to draw as its arguments:
// pending[data]'s temporary first, then each image's (in the order of `images`, the order of
// the script's gnuplot_file_variable lines), and checks that every image was written. When it
// fails, the files before the first image (the numbers, worth keeping; the script redraws
// them) are committed, the images of an older run removed rather than left beside them, and it
// throws "plot: why; wrote A, B and C, no images".
void draw_images(const std::vector<fs::path>& files,
                 const std::vector<std::unique_ptr<PendingFile>>& pending, std::size_t data,
                 std::size_t script, const std::vector<std::size_t>& images) {
  auto named = [&](std::size_t i) { return PendingName{pending[i]->temporary(), files[i].string()}; };
  std::vector<PendingName> args = {named(data)};
  for (const std::size_t i : images) args.push_back(named(i));
  try {
    run_gnuplot(named(script), args);
    for (const std::size_t i : images) {
      std::error_code ec;
      if (fs::file_size(pending[i]->temporary(), ec) == 0 || ec)
        throw std::runtime_error("gnuplot wrote no " + files[i].extension().string().substr(1) + " image");
    }
  } catch (const std::exception& e) {
    const std::size_t kept = images.front();
    std::vector<PendingFile*> numbers;
    std::string wrote = files[0].string();
    for (std::size_t i = 0; i < kept; ++i) {
      numbers.push_back(pending[i].get());
      if (i > 0) wrote += (i + 1 == kept ? " and " : ", ") + files[i].filename().string();
    }
    std::vector<fs::path> older;
    for (const std::size_t i : images) older.push_back(files[i]);
    commit_all(numbers, older);
    throw std::runtime_error(std::string("plot: ") + e.what() + "; wrote " + wrote + ", no images");
  }
}

// The files of `all` that are not in `kept`: what an older run left that this one does not write.
std::vector<fs::path> not_in(const std::vector<fs::path>& all, const std::vector<fs::path>& kept) {
  std::vector<fs::path> out;
  for (const auto& f : all)
    if (std::find(kept.begin(), kept.end(), f) == kept.end()) out.push_back(f);
  return out;
}

// Commits every pending file, then removes the files of `all` that were not written.
void commit_set(const std::vector<std::unique_ptr<PendingFile>>& pending,
                const std::vector<fs::path>& written, const std::vector<fs::path>& all) {
  std::vector<PendingFile*> files;
  for (const auto& p : pending) files.push_back(p.get());
  commit_all(files, not_in(all, written));
}

// The table's second part: per agent, the mean of each counter without a place in the first
// (own_counters), and on a world with routes the shares of first choices and of arrivals by
// route; one row per trial, one column per group. Empty when there is none of them.
std::string measures_table(const ExperimentResult& r) {
  const char* unit = r.config.errors_per_day ? "day" : "trial";
  std::string routes;
  for (const std::string& route : r.routes) routes += (routes.empty() ? "" : "/") + route;
  // A block: its title, then per trial and group value(stats), or "-" where the trial's phase
  // leaves `measure` out.
  const auto block = [&](std::size_t a, const std::string& title, const std::string& measure, auto value) {
    std::string out = format("%s animats, %s\n%5s", agent_name(r.config.agents[a]), title.c_str(), unit);
    for (const Group& g : r.config.groups) out += format(" %20s", g.shown_name(r.config.variants).c_str());
    out += "\n";
    for (std::uint32_t t = 0; t < r.config.trials; ++t) {
      out += format("%5u", t + 1);
      for (std::size_t g = 0; g < r.stats[a].size(); ++g)
        out += format(" %20s", measured(r.config.groups[g], t + 1, measure) ? value(r.stats[a][g][t]).c_str() : "-");
      out += "\n";
    }
    return out;
  };
  std::string out;
  for (std::size_t a = 0; a < r.stats.size(); ++a) {
    for (const std::size_t k : own_counters(r.counters))
      out += block(a, "mean " + r.counters[k] + " per " + unit + " (the world's counter)", r.counters[k],
                   [&](const TrialStats& s) { return format("%.2f", s.counters[k].mean); });
    if (r.routes.empty()) continue;
    out += block(a, "first choice by route, % of animats (" + routes + ")", kChoiceMeasure,
                 [](const TrialStats& s) { return route_shares(s.choice); });
    out += block(a, "route of arrival, % of animats (" + routes + ")", kArrivalMeasure,
                 [](const TrialStats& s) { return route_shares(s.arrival); });
  }
  return out;
}

}  // namespace

std::string results_csv_header(const std::vector<std::string>& counters, const std::vector<std::string>& routes,
                               const std::vector<std::string>& variants, bool knowledge) {
  std::string out = kResultsCsvHeader;
  // The world's other counters (own_counters), each summarised as the errors are.
  for (const std::size_t k : own_counters(counters))
    for (const char* column : {"_mean", "_median", "_ci95_low", "_ci95_high"}) out += "," + csv_field(counters[k] + column);
  // A world with routes: the share of first choices and of arrivals by each route.
  for (const std::string& route : routes) out += ",choice_" + route;
  for (const std::string& route : routes) out += ",arrival_" + route;
  for (const std::string& v : variants) out += "," + v;  // a protocol's variants
  if (knowledge) out += ",knowledge_mean";  // only when asked: the CSV is as it was
  return out;
}

std::string results_csv(const ExperimentResult& r) {
  std::string out = results_csv_header(r.counters, r.routes, r.config.variants, r.config.knowledge) + "\n";
  for (std::size_t a = 0; a < r.stats.size(); ++a) {
    for (std::size_t g = 0; g < r.stats[a].size(); ++g) {
      const Group& group = r.config.groups[g];
      for (const TrialStats& s : r.stats[a][g]) {
        const TrialPlan plan = trial_plan(r.schedules[g], s.trial);
        // A measure the trial's phase leaves out (srse-protocol(5), MEASURES) has empty fields.
        const auto shown = [&](const std::string& measure) { return measured(group, s.trial, measure); };
        out += format("%s,%s,%s,\"%s\",%u,%d,%d,%u,", r.config.name.c_str(), agent_name(r.config.agents[a]),
                      group.name.c_str(), group.label.c_str(), s.trial, plan.rewarded ? 1 : 0,
                      plan.asserted ? 1 : 0, s.animats);
        out += shown(kStepsCounter) ? format("%.4f,%.1f,%.4f,%.4f,%.1f,%.1f,%.4f,", s.mean, s.median, s.ci_low,
                                             s.ci_high, s.p025, s.p975, s.optimal)
                                    : std::string(",,,,,,,");
        out += format("%.4f,%llu,", s.reached, static_cast<unsigned long long>(r.shortest[g][s.trial - 1]));
        // The world's errors counter, or nothing when it has none (the columns stay in place).
        out += r.has_errors && shown(kErrorsCounter) ? spread_columns(s.errors, 1) : std::string(",,,");
        // The world's time_ms in simulated seconds, or nothing when it has none.
        out += "," + (r.has_seconds && shown(kTimeCounter) ? spread_columns(s.seconds, 4) : std::string(",,,"));
        for (const std::size_t k : own_counters(r.counters))
          out += "," + (shown(r.counters[k]) ? spread_columns(s.counters[k], 1) : std::string(",,,"));
        for (const double share : s.choice) out += shown(kChoiceMeasure) ? format(",%.4f", share) : ",";
        for (const double share : s.arrival) out += shown(kArrivalMeasure) ? format(",%.4f", share) : ",";
        for (const std::string& value : group.variant) out += "," + value;
        if (r.config.knowledge) out += s.knowledge >= 0 ? format(",%.4f", s.knowledge) : std::string(",");
        out += "\n";
      }
    }
  }
  return out;
}

std::string per_animat_csv(const ExperimentResult& r) {
  std::string out = "agent,group,animat,trial,steps,reached";
  for (const std::string& name : r.counters) out += "," + csv_field(name);
  out += ",choice,route";
  for (const std::string& v : r.config.variants) out += "," + v;
  out += "\n";
  // A route's name, or nothing for none (no route entered, not arrived, a world without routes).
  const auto route = [&](const std::vector<std::uint32_t>& routes, std::uint32_t t, bool arrived) {
    return t < routes.size() && arrived && routes[t] < r.routes.size() ? r.routes[routes[t]] : std::string();
  };
  for (std::size_t a = 0; a < r.runs.size(); ++a)
    for (std::size_t g = 0; g < r.runs[a].size(); ++g) {
      const Group& group = r.config.groups[g];
      for (std::size_t i = 0; i < r.runs[a][g].size(); ++i) {
        const AnimatRun& run = r.runs[a][g][i];
        for (std::uint32_t t = 0; t < run.steps.size(); ++t) {
          out += format("%s,%s,%zu,%u,%llu,%d", agent_name(r.config.agents[a]), group.name.c_str(), i, t + 1,
                        static_cast<unsigned long long>(run.steps[t]), run.reached[t] ? 1 : 0);
          for (const std::uint64_t value : run.counters[t]) out += format(",%llu", static_cast<unsigned long long>(value));
          out += "," + route(run.first_route, t, true) + "," + route(run.arrival_route, t, run.reached[t] != 0);
          for (const std::string& value : group.variant) out += "," + value;
          out += "\n";
        }
      }
    }
  return out;
}

std::string results_table(const ExperimentResult& r) {
  std::string out;
  const bool errors = r.config.errors_per_day;  // tolman-honzik: errors per day, like fig. 1
  for (std::size_t a = 0; a < r.stats.size(); ++a) {
    if (errors) {
      out += format("%s animats (%u per group, reward protocol %s), mean errors per day [mean "
                    "steps]\n",
                    agent_name(r.config.agents[a]), r.config.animats,
                    protocol_name(r.config.protocol));
      out += "  day";
    } else {
      // A route of 0 steps is one the search did not find (the end unreachable, or places that
      // look alike): no share of animats can be said to take it.
      out += format("%s animats (%u per group, reward protocol %s), mean steps per trial ",
                    agent_name(r.config.agents[a]), r.config.animats, protocol_name(r.config.protocol));
      out += r.phase_routes_differ ? format("[%% on the shortest route of the trial's phase; %llu steps "
                                            "in the experiment's world]\n",
                                            static_cast<unsigned long long>(r.shortest_route))
             : r.shortest_route > 0 ? format("[%% on the shortest route, %llu steps]\n",
                                           static_cast<unsigned long long>(r.shortest_route))
                                  : std::string("(the shortest route is unknown)\n");
      out += "trial";
    }
    for (const Group& g : r.config.groups)
      out += format(r.has_seconds ? " %31s" : " %20s", g.shown_name(r.config.variants).c_str());
    out += "\n";
    for (std::uint32_t t = 0; t < r.config.trials; ++t) {
      out += format("%5u", t + 1);
      for (std::size_t g = 0; g < r.stats[a].size(); ++g) {
        const TrialStats& s = r.stats[a][g][t];
        const TrialPlan plan = trial_plan(r.schedules[g], t + 1);
        const char* mark = plan.asserted ? "*" : plan.rewarded ? "o" : " ";
        const bool steps = measured(r.config.groups[g], t + 1, kStepsCounter);
        out += errors ? " " + cell(measured(r.config.groups[g], t + 1, kErrorsCounter), 9, 2, s.errors.mean) + mark +
                            "[" + cell(steps, 7, 1, s.mean) + "]"
               : " " + cell(steps, 12, 1, s.mean) + mark +
                     (steps && (r.shortest_route > 0 || r.phase_routes_differ) ? format("[%3.0f%%]", 100 * s.optimal)
                                                                               : std::string(6, ' '));
        if (r.has_seconds) out += " " + cell(measured(r.config.groups[g], t + 1, kTimeCounter), 9, 2, s.seconds.mean) + "s";
      }
      out += "\n";
    }
  }
  if (r.has_seconds) out += "(s: mean simulated seconds per trial, the world's time_ms)\n";
  out += r.config.protocol == RewardProtocol::kFound
             ? "(o reward found on arrival; * goal asserted at the start of the trial)\n"
             : "(* rewarded: goal asserted at the start of the trial)\n";
  const auto names_measures = [](const Group& g) {
    return std::any_of(g.phases.begin(), g.phases.end(), [](const GroupPhase& p) { return !p.measure.empty(); });
  };
  if (std::any_of(r.config.groups.begin(), r.config.groups.end(), names_measures))
    out += "(-: a measure the trial's phase leaves out, srse-protocol(5) measure)\n";
  return out + measures_table(r);
}

void check_plotter() {
  if (const char* path = std::getenv("PATH")) {
    std::string_view rest = path;
    while (true) {
      const auto colon = rest.find(':');
      const std::string dir(rest.substr(0, colon));
      if (::access(((dir.empty() ? std::string(".") : dir) + "/gnuplot").c_str(), X_OK) == 0) return;
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  throw std::runtime_error("plot: gnuplot: not found in PATH (install gnuplot-nox, or give --no-plot)");
}

namespace {

// The gnuplot variables that name the images of results_files(), in its order (files 3..).
std::vector<const char*> image_variables(bool errors, bool seconds) {
  std::vector<const char*> vars = {"png", "svg"};
  if (errors) vars.insert(vars.end(), {"steps_png", "steps_svg"});
  if (seconds) vars.insert(vars.end(), {"seconds_png", "seconds_svg"});
  return vars;
}

}  // namespace

std::vector<fs::path> results_files(const std::string& name, const fs::path& dir, bool plot,
                                    bool seconds, bool errors) {
  std::vector<fs::path> files = {dir / (name + ".csv")};
  if (plot)
    for (const char* ext : {".dat", ".gp", ".png", ".svg"}) files.push_back(dir / (name + ext));
  if (plot && errors)  // errors per day in NAME.png/.svg, steps in NAME-steps.*
    for (const char* ext : {"-steps.png", "-steps.svg"}) files.push_back(dir / (name + ext));
  if (plot && seconds)  // the world's simulated seconds per trial
    for (const char* ext : {"-seconds.png", "-seconds.svg"}) files.push_back(dir / (name + ext));
  return files;
}

// gnuplot data: one block per series (agent, group), blocks separated by two blank lines, with
// the errors columns for an experiment that plots them and the seconds columns for a world that
// reports them. `steps`, `errors` and `seconds` get the plot commands of the three plots.
std::string plot_data(const ExperimentResult& r, std::string& steps, std::string& errors,
                      std::string& seconds) {
  const bool with_errors = r.config.errors_per_day;
  const bool with_seconds = r.has_seconds;
  std::string dat;
  int index = 0;
  for (std::size_t a = 0; a < r.stats.size(); ++a) {
    for (std::size_t g = 0; g < r.stats[a].size(); ++g, ++index) {
      dat += "# " + series_name(r, a, g) + "\n# trial mean median ci95_low ci95_high" +
             (with_errors ? " errors_mean errors_median errors_ci95_low errors_ci95_high" : "") +
             (with_seconds ? " seconds_mean seconds_median seconds_ci95_low seconds_ci95_high" : "") +
             "\n";
      for (const TrialStats& s : r.stats[a][g]) {
        dat += format("%u %.4f %.1f %.4f %.4f", s.trial, s.mean, s.median,
                      std::max(s.ci_low, 1.0), s.ci_high);
        if (with_errors)
          dat += format(" %.4f %.1f %.4f %.4f", s.errors.mean, s.errors.median, s.errors.ci_low,
                        s.errors.ci_high);
        if (with_seconds)
          dat += format(" %.4f %.4f %.4f %.4f", s.seconds.mean, s.seconds.median, s.seconds.ci_low,
                        s.seconds.ci_high);
        dat += "\n";
      }
      dat += "\n\n";
      // One colour per agent, one dash pattern and point shape per group.
      auto add = [&](std::string& plots, int column) {
        if (!plots.empty()) plots += ", \\\n     ";
        plots += format("data index %d using 1:%d with linespoints lw 2 lc %zu dt %zu pt %zu title ",
                        index, column, a + 1, g + 1, g + 5) +
                 gnuplot_text(series_name(r, a, g) + ": " + r.config.groups[g].label);
      };
      add(steps, 2);
      if (with_errors) add(errors, 6);
      if (with_seconds) add(seconds, with_errors ? 10 : 6);
    }
  }
  return dat;
}

// One script draws every image. The file names are variables whose defaults are the final
// names, so the saved NAME.gp redraws the plots by itself; srse runs it on temporaries. Steps
// per trial are on a log axis like the paper's figure 3; tolman-honzik's errors per day on a
// linear one like its figure 1, in NAME.png/.svg, and its steps in NAME-steps.png/.svg; a
// world's simulated seconds per trial on a linear axis in NAME-seconds.png/.svg.
std::string plot_script(const ExperimentResult& r, const std::vector<fs::path>& files,
                        const std::string& steps, const std::string& errors, const std::string& seconds) {
  const std::string name = r.config.name;
  const bool with_errors = r.config.errors_per_day;
  const std::string title =
      name + ": " + r.config.world_file.substr(r.config.world_file.find_last_of('/') + 1) + ", " +
      std::to_string(r.config.animats) + " animats per group, reward " +
      (r.config.protocol == RewardProtocol::kFound ? "found on arrival" : "asserted at trial start");
  const std::string steps_png = with_errors ? "steps_png" : "png";
  const std::string steps_svg = with_errors ? "steps_svg" : "svg";
  const std::string unit = with_errors ? "day" : "trial";
  std::string script = "# The plots of srse experiment " + name + " (srse-experiment(1)), drawn from " +
                       files[1].filename().string() + " beside this script:\n#   gnuplot " +
                       files[2].filename().string() + "\n";
  script += gnuplot_preamble();
  // The files: data is argument 1 of `gnuplot -c`, the images 2.. (draw_images' order).
  script += gnuplot_file_variable("data", 1, files[1].filename().string());
  const std::vector<const char*> vars = image_variables(r.config.errors_per_day, r.has_seconds);
  for (std::size_t i = 3; i < files.size(); ++i)
    script += gnuplot_file_variable(vars[i - 3], int(i - 1), files[i].filename().string());
  script += "set title " + gnuplot_text(title) + " noenhanced\nset grid\nset key outside right top vertical\n";
  script += "set xrange [0.5:" + std::to_string(r.config.trials) + ".5]\nset xlabel '" + unit + "'\n";
  if (with_errors) {
    script += "set ylabel 'mean errors/day'\nset yrange [0:*]\n";
    script += "set terminal pngcairo size 1200,640 font 'sans,11'\nset output png\n";
    script += "plot " + errors + "\n";
    script += "set terminal svg size 1200,640 dynamic font 'sans,11'\nset output svg\nreplot\n";
    script += "unset output\n";
  }
  if (r.has_seconds) {
    script += "set ylabel 'mean simulated seconds/" + unit + "'\nset yrange [0:*]\n";
    script += "set terminal pngcairo size 1200,640 font 'sans,11'\nset output seconds_png\n";
    script += "plot " + seconds + "\n";
    script += "set terminal svg size 1200,640 dynamic font 'sans,11'\nset output seconds_svg\nreplot\n";
    script += "unset output\n";
  }
  script += "set ylabel 'steps/" + unit + " (log scale)'\nset logscale y\nset yrange [*:*]\n";
  if (r.shortest_route > 0)
    script += format("set yrange [%g:*]\nset arrow from graph 0, first %llu to graph 1, first "
                     "%llu nohead dt 3 lc 'gray40'\nset label 'shortest route (%llu steps)' at "
                     "graph 0.02, first %g tc 'gray40'\n",
                     0.7 * double(r.shortest_route),
                     static_cast<unsigned long long>(r.shortest_route),
                     static_cast<unsigned long long>(r.shortest_route),
                     static_cast<unsigned long long>(r.shortest_route),
                     0.9 * double(r.shortest_route));
  script += "set terminal pngcairo size 1200,640 font 'sans,11'\nset output " + steps_png + "\n";
  script += "plot " + steps + "\n";
  script += "set terminal svg size 1200,640 dynamic font 'sans,11'\nset output " + steps_svg +
            "\nreplot\n";
  script += "unset output\n";
  return script;
}

std::vector<fs::path> write_results(const ExperimentResult& r, const fs::path& dir, bool plot) {
  check_output_directory(dir, "--out");
  const std::string name = r.config.name;
  const std::vector<fs::path> files = results_files(name, dir, plot, r.has_seconds, r.config.errors_per_day);
  // Every file is made under a temporary name first and all are renamed together at the end:
  // a failure or an interruption leaves DIR as it was, never a new CSV beside an old plot.
  std::vector<std::unique_ptr<PendingFile>> pending;
  for (const auto& f : files) pending.push_back(std::make_unique<PendingFile>(f));
  pending[0]->write(results_csv(r));
  if (plot) {
    std::string steps, errors, seconds;
    pending[1]->write(plot_data(r, steps, errors, seconds));
    pending[2]->write(plot_script(r, files, steps, errors, seconds));
    // The images are files 3.. : png, svg, then (errors per day) steps_png, steps_svg, then
    // (time_ms) seconds_png, seconds_svg.
    std::vector<std::size_t> images;
    for (std::size_t i = 3; i < files.size(); ++i) images.push_back(i);
    draw_images(files, pending, 1, 2, images);
  }
  // The files of an older run that these results do not have (its plots, after --no-plot; its
  // seconds plot, for a world without time_ms) go in the same commit: none is left to disagree.
  commit_set(pending, files, results_files(name, dir, true, true, true));
  return files;
}

namespace {

// FILE.csv -> FILE<suffix>; a name without ".csv" gets the suffix appended.
fs::path beside(const fs::path& csv, const std::string& suffix) {
  fs::path p = csv;
  if (p.extension() == ".csv") p.replace_extension();
  return p.string() + suffix;
}

}  // namespace

const char* const kTrajectoryCsvHeader = "trial,step,tick,t,x,y,heading";

Trajectory::Trajectory(Geometry geometry, std::string title)
    : geometry_(std::move(geometry)), title_(std::move(title)) {}

void Trajectory::add(std::uint64_t trial, std::uint64_t step, std::size_t tick, const Pose& pose) {
  // %.9g: nine significant digits, enough for a millimetre on a map of 100 km.
  rows_ += format("%llu,%llu,%zu,%.9g,%.9g,%.9g,%.9g\n", static_cast<unsigned long long>(trial),
                  static_cast<unsigned long long>(step), tick, pose.t, pose.x, pose.y, pose.heading);
  if (size_++ == 0) first_ = pose;
  last_ = pose;
  trials_ = std::max(trials_, trial);
}

std::string Trajectory::csv() const { return std::string(kTrajectoryCsvHeader) + "\n" + rows_; }

std::string Trajectory::plot_script(const fs::path& csv, const fs::path& png) const {
  const Geometry& g = geometry_;
  std::string script;
  script += "# The path of srse run --trajectory (srse-run(1)), drawn from " + printable(csv.filename().string()) +
            " beside this script:\n#   gnuplot " + printable(beside(csv, ".gp").filename().string()) + "\n";
  script += gnuplot_preamble();
  script += gnuplot_file_variable("data", 1, csv.filename().string());  // `gnuplot -c` arguments
  script += gnuplot_file_variable("png", 2, png.filename().string());
  // About 800 pixels along the longer side, the other in proportion (plus the margins).
  const double scale = 800 / std::max(g.width, g.height);
  script += format("set terminal pngcairo size %d,%d font 'sans,10'\nset output png\n",
                   int(g.width * scale) + 260, int(g.height * scale) + 160);
  script += "set title " + gnuplot_text(title_) + " noenhanced\n";
  script += "set datafile separator ','\nset size ratio -1\n";  // equal scales on both axes
  script += format("set xrange [0:%.9g]\nset yrange [0:%.9g]\n", g.width, g.height);
  script += "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset key off\n";
  for (std::size_t i = 0; i < g.walls.size(); ++i) {
    const Box& b = g.walls[i];
    script += format("set object %zu rect from %.9g,%.9g to %.9g,%.9g fc rgb 'gray35' "
                     "fs solid 1.0 noborder behind\n",
                     i + 1, b.x0, b.y0, b.x1, b.y1);
  }
  script += format("set label 'start' at %.9g,%.9g point pt 7 ps 2 lc rgb 'forest-green' "
                   "offset 1,1 front\n",
                   first_.x, first_.y);
  script += format("set label 'end' at %.9g,%.9g point pt 5 ps 2 lc rgb 'red' offset 1,-1 front\n",
                   last_.x, last_.y);
  script += format("set cblabel 'trial'\nset cbrange [1:%llu]\nset palette rgb 33,13,10\n",
                   static_cast<unsigned long long>(std::max<std::uint64_t>(trials_, 2)));
  // A segment from each pose to the next within a trial, coloured by the trial: one pass over
  // the CSV. `px`, `py` carry the pose before; a trial's first row (step 0) starts no segment.
  // (A curve per trial, `plot for`, would hold every row once per trial: minutes and gigabytes
  // for a thousand trials.)
  script += "px = NaN; py = NaN\n";
  script += "plot data skip 1 using (x0 = px, px = column(5), x0):(y0 = py, py = column(6), y0):"
            "(column(2) == 0 ? NaN : px - x0):(py - y0):1 with vectors nohead lw 2 lc palette\n";
  script += "unset output\n";
  return script;
}


std::vector<fs::path> trajectory_files(const fs::path& csv, bool plot) {
  std::vector<fs::path> files = {csv};
  if (plot) files.insert(files.end(), {beside(csv, ".gp"), beside(csv, ".png")});
  return files;
}

std::vector<fs::path> write_trajectory(const Trajectory& t, const fs::path& csv, bool plot) {
  const std::vector<fs::path> files = trajectory_files(csv, plot);
  std::vector<std::unique_ptr<PendingFile>> pending;
  for (const auto& f : files) pending.push_back(std::make_unique<PendingFile>(f));
  pending[0]->write(t.csv());
  if (plot) {
    pending[1]->write(t.plot_script(files[0], files[2]));
    draw_images(files, pending, 0, 1, {2});
  }
  commit_set(pending, files, trajectory_files(csv, true));  // --no-plot: no older plot is left
  return files;
}


std::vector<fs::path> sweep_files(const fs::path& dir, bool plot) {
  std::vector<fs::path> files = {dir / "sweep.csv"};
  if (plot)
    for (const char* name : {"sweep.dat", "sweep.gp", "sweep.png", "sweep.svg"}) files.push_back(dir / name);
  return files;
}

namespace {

// A count of the sweep's CSV (a point or a trial), checked: the CSV may come from shards.
std::uint64_t sweep_number(const std::string& field, std::size_t line, std::uint64_t max) {
  if (field.empty() || field.size() > 18 || field.find_first_not_of("0123456789") != std::string::npos ||
      std::stoull(field) > max)
    throw std::runtime_error("plot: line " + std::to_string(line) + ": '" + field + "' is not a number of 0.." +
                             std::to_string(max));
  return std::stoull(field);
}

}  // namespace

std::string sweep_plot(const std::string& csv, std::string& data) {
  const auto lines = text_lines(csv);
  const auto header = lines.empty() ? std::vector<std::string>{} : csv_fields(lines[0]);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error("plot: the CSV has no column '" + name + "'");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t c_point = column("point"), c_agent = column("agent"), c_group = column("group"),
                    c_trial = column("trial"), c_mean = column("mean"), c_exp = column("experiment");
  std::vector<std::size_t> c_axes;
  std::string axes;
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c].compare(0, 2, "--") == 0) {
      c_axes.push_back(c);
      axes += (axes.empty() ? "" : " ") + header[c];
    }
  // Per series (in order of appearance): per point, the mean of its last trial.
  std::vector<std::string> series;
  std::vector<std::map<std::uint64_t, std::pair<std::uint64_t, std::string>>> last;
  std::vector<std::string> labels;
  std::string experiment;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = csv_fields(lines[i]);
    if (f.size() != header.size()) throw std::runtime_error("plot: line " + std::to_string(i + 1) + " has " +
                                                            std::to_string(f.size()) + " fields");
    const std::uint64_t point = sweep_number(f[c_point], i + 1, kMaxSweepPoints - 1);
    const std::uint64_t trial = sweep_number(f[c_trial], i + 1, std::uint64_t(1) << 32);
    if (experiment.empty()) experiment = f[c_exp];
    if (point >= labels.size()) {
      std::string label;
      for (auto c : c_axes) label += (label.empty() ? "" : " ") + f[c];
      labels.resize(point + 1);
      labels[point] = label;
    }
    const std::string name = f[c_agent] + " " + f[c_group];
    auto s = std::find(series.begin(), series.end(), name);
    if (s == series.end()) {
      series.push_back(name);
      last.emplace_back();
      s = series.end() - 1;
    }
    auto& slot = last[static_cast<std::size_t>(s - series.begin())][point];
    if (trial >= slot.first) slot = {trial, f[c_mean]};
  }
  data.clear();
  std::string plots;
  for (std::size_t s = 0; s < series.size(); ++s) {
    data += "# " + printable(series[s]) + "\n# point mean_steps_last_trial\n";
    for (const auto& [point, value] : last[s]) data += std::to_string(point) + " " + value.second + "\n";
    data += "\n\n";
    plots += (plots.empty() ? "" : ", \\\n     ") +
             format("data index %zu using 1:2 with linespoints lw 2 lc %zu pt %zu title ", s, s + 1, s % 10 + 4) +
             gnuplot_text(series[s]);
  }
  std::string script;
  script += "# The plot of srse sweep (srse-sweep(1)), drawn from sweep.dat beside this script:\n";
  script += "#   gnuplot sweep.gp\n";
  script += gnuplot_preamble();
  script += gnuplot_file_variable("data", 1, "sweep.dat");  // `gnuplot -c` arguments: write_sweep's
  script += gnuplot_file_variable("png", 2, "sweep.png");
  script += gnuplot_file_variable("svg", 3, "sweep.svg");
  script += "set title " + gnuplot_text("sweep of " + experiment + ": mean steps in the last trial of each grid point") + "\n";
  script += "set grid\nset key outside right top vertical\nset logscale y\n";
  script += "set xlabel " + gnuplot_text("grid point" + (axes.empty() ? "" : ": " + axes)) + "\n";
  script += "set ylabel 'mean steps, last trial (log scale)'\n";
  script += "set xrange [-0.5:" + std::to_string(labels.size()) + "-0.5]\n";
  if (labels.size() <= 64 && !c_axes.empty()) {
    script += "set xtics rotate by -45 (";
    for (std::size_t p = 0; p < labels.size(); ++p)
      script += (p ? ", " : "") + gnuplot_tic_label(labels[p]) + " " + std::to_string(p);
    script += ")\n";
  }
  script += "set terminal pngcairo size 1200,640 font 'sans,11'\nset output png\n";
  script += "plot " + (plots.empty() ? std::string("NaN notitle") : plots) + "\n";
  script += "set terminal svg size 1200,640 dynamic font 'sans,11'\nset output svg\nreplot\nunset output\n";
  return script;
}

std::vector<fs::path> write_sweep(const std::string& csv, const fs::path& dir, bool plot) {
  check_output_directory(dir, "--out");
  const auto files = sweep_files(dir, plot);
  std::vector<std::unique_ptr<PendingFile>> pending;
  for (const auto& f : files) pending.push_back(std::make_unique<PendingFile>(f));
  pending[0]->write(csv);
  if (plot) {
    std::string data;
    pending[2]->write(sweep_plot(csv, data));
    pending[1]->write(data);
    draw_images(files, pending, 1, 2, {3, 4});
  }
  commit_set(pending, files, sweep_files(dir, true));  // --no-plot: no older plot is left
  return files;
}

}  // namespace srse
