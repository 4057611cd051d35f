#include "io/results.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace srse {

namespace fs = std::filesystem;

const char* const kResultsCsvHeader =
    "experiment,agent,group,label,trial,rewarded,animats,mean,median,ci95_low,ci95_high,"
    "p2_5,p97_5,optimal_fraction,reached_fraction,shortest_route";

namespace {

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string series_name(const ExperimentResult& r, std::size_t a, std::size_t g) {
  const std::string group = r.config.groups[g].name;
  return r.config.agents.size() > 1 ? std::string(agent_name(r.config.agents[a])) + " " + group
                                    : group;
}

// Runs argv[0] with the arguments, waits, and throws unless it exits 0.
void run_program(const std::vector<std::string>& argv) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(argv[0] + ": cannot start");
  if (pid == 0) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    throw std::runtime_error(argv[0] + ": not found (install gnuplot-nox)");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(argv[0] + ": failed on " + argv.back());
}

}  // namespace

std::string results_csv(const ExperimentResult& r) {
  std::string out = std::string(kResultsCsvHeader) + "\n";
  for (std::size_t a = 0; a < r.stats.size(); ++a) {
    for (std::size_t g = 0; g < r.stats[a].size(); ++g) {
      const Group& group = r.config.groups[g];
      for (const TrialStats& s : r.stats[a][g]) {
        out += format("%s,%s,%s,\"%s\",%u,%d,%u,%.4f,%.1f,%.4f,%.4f,%.1f,%.1f,%.4f,%.4f,%llu\n",
                      r.config.name.c_str(), agent_name(r.config.agents[a]), group.name.c_str(),
                      group.label.c_str(), s.trial, group.rewarded(s.trial) ? 1 : 0, s.animats,
                      s.mean, s.median, s.ci_low, s.ci_high, s.p025, s.p975, s.optimal,
                      s.reached, static_cast<unsigned long long>(r.shortest_route));
      }
    }
  }
  return out;
}

std::string results_table(const ExperimentResult& r) {
  std::string out;
  for (std::size_t a = 0; a < r.stats.size(); ++a) {
    out += format("%s animats (%u per group), mean steps per trial [%% on the shortest route, %llu "
                  "steps]\n",
                  agent_name(r.config.agents[a]), r.config.animats,
                  static_cast<unsigned long long>(r.shortest_route));
    out += "trial";
    for (const Group& g : r.config.groups) out += format(" %20s", g.name.c_str());
    out += "\n";
    for (std::uint32_t t = 0; t < r.config.trials; ++t) {
      out += format("%5u", t + 1);
      for (std::size_t g = 0; g < r.stats[a].size(); ++g) {
        const TrialStats& s = r.stats[a][g][t];
        out += format(" %12.1f%s[%3.0f%%]", s.mean, r.config.groups[g].rewarded(t + 1) ? "*" : " ",
                      100 * s.optimal);
      }
      out += "\n";
    }
  }
  out += "(* rewarded trial)\n";
  return out;
}

std::vector<fs::path> write_results(const ExperimentResult& r, const fs::path& dir, bool plot) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(dir.string() + ": cannot create directory: " +
                             (ec ? ec.message() : std::string("not a directory")));
  const std::string name = r.config.name;
  std::vector<fs::path> written;
  const fs::path csv = dir / (name + ".csv");
  write_file_atomically(csv, results_csv(r));
  written.push_back(csv);
  if (!plot) return written;

  // gnuplot data: one block per series (agent, group), blocks separated by two blank lines.
  std::string dat, plots;
  int index = 0;
  for (std::size_t a = 0; a < r.stats.size(); ++a) {
    for (std::size_t g = 0; g < r.stats[a].size(); ++g, ++index) {
      dat += "# " + series_name(r, a, g) + "\n# trial mean median ci95_low ci95_high\n";
      for (const TrialStats& s : r.stats[a][g])
        dat += format("%u %.4f %.1f %.4f %.4f\n", s.trial, s.mean, s.median,
                      std::max(s.ci_low, 1.0), s.ci_high);
      dat += "\n\n";
      if (!plots.empty()) plots += ", \\\n     ";
      // One colour per agent, one dash pattern and point shape per group.
      plots += format("data index %d using 1:2 with linespoints lw 2 lc %zu dt %zu pt %zu "
                      "title '%s: %s'",
                      index, a + 1, g + 1, g + 5, series_name(r, a, g).c_str(),
                      r.config.groups[g].label.c_str());
    }
  }
  const fs::path datf = dir / (name + ".dat"), gp = dir / (name + ".gp");
  write_file_atomically(datf, dat);
  written.push_back(datf);
  const std::string title =
      name + ": " + r.config.world_file.substr(r.config.world_file.find_last_of('/') + 1) + ", " +
      std::to_string(r.config.animats) + " animats per group";
  // One script draws both images. The output names are variables with the final names as
  // defaults, so the saved NAME.gp redraws the plot by itself; here gnuplot writes temporaries
  // that are renamed once both are complete.
  std::string script;
  script += "if (!exists('png')) png = '" + (dir / (name + ".png")).string() + "'\n";
  script += "if (!exists('svg')) svg = '" + (dir / (name + ".svg")).string() + "'\n";
  script += "data = '" + datf.string() + "'\n";
  script += "set title '" + title + "'\nset xlabel 'trial'\nset ylabel 'steps/trial (log scale)'\n";
  script += "set logscale y\nset grid\nset key outside right top vertical\nset xrange [0.5:" +
            std::to_string(r.config.trials) + ".5]\n";
  if (r.shortest_route > 0)
    script += format("set yrange [%g:*]\nset arrow from graph 0, first %llu to graph 1, first "
                     "%llu nohead dt 3 lc 'gray40'\nset label 'shortest route (%llu steps)' at "
                     "graph 0.02, first %g tc 'gray40'\n",
                     0.7 * double(r.shortest_route),
                     static_cast<unsigned long long>(r.shortest_route),
                     static_cast<unsigned long long>(r.shortest_route),
                     static_cast<unsigned long long>(r.shortest_route),
                     0.9 * double(r.shortest_route));
  script += "set terminal pngcairo size 1200,640 font 'sans,11'\nset output png\n";
  script += "plot " + plots + "\n";
  script += "set terminal svg size 1200,640 dynamic font 'sans,11'\nset output svg\nreplot\n";
  script += "unset output\n";
  write_file_atomically(gp, script);
  written.push_back(gp);
  const std::string tag = ".tmp." + std::to_string(::getpid());
  const fs::path png = dir / (name + ".png"), svg = dir / (name + ".svg");
  const fs::path png_tmp = dir / (name + tag + ".png"), svg_tmp = dir / (name + tag + ".svg");
  try {
    run_program({"gnuplot", "-e", "png='" + png_tmp.string() + "'; svg='" + svg_tmp.string() + "'",
                 gp.string()});
    fs::rename(png_tmp, png);
    fs::rename(svg_tmp, svg);
  } catch (const std::exception& e) {
    fs::remove(png_tmp, ec);
    fs::remove(svg_tmp, ec);
    throw std::runtime_error(std::string("plot: ") + e.what());
  }
  written.push_back(png);
  written.push_back(svg);
  return written;
}

}  // namespace srse
