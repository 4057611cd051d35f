// The experiments' measurements (srse-experiment(1), COUNTERS; srse-protocol(5), MEASURES):
// every counter a world declares summarised per trial in the CSV and the table, the rows of
// --per-animat, the routes in the table, and a phase's `measure =`. The world is the counting
// test plugin with more-counters=on (errors, steps, cell, in-cul; tests/plugins/counting_plugin.cpp)
// and, for routes, grid-maze on worlds/latent-33-detour.maze. Every expected figure is worked
// out here from the runs' raw values, not taken from the code under test.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <catch2/catch.hpp>

#include "io/results.hpp"
#include "run/protocol.hpp"
#include "run/sweep.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

std::string counting_world() { return (test::source_dir() / "tests" / "counting-6.world").string(); }

ExperimentConfig counting_config() {
  ExperimentConfig c;
  c.name = "latent-learning";
  c.world_file = counting_world();
  c.plugin = std::string(SRSE_TEST_PLUGIN_DIR) + "/counting.so";
  c.world_params = {{"more-counters", "on"}};
  c.agents = {AgentKind::kSrse, AgentKind::kQ};
  c.groups = latent_learning_groups(2);
  c.animats = 5;
  c.trials = 3;
  c.max_steps = 40;  // some trials end at the cap, so the counters differ between animats
  return c;
}

std::string fixed(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// The CSV's rows as name -> field maps (the header's names).
std::vector<std::map<std::string, std::string>> rows_of(const std::string& csv) {
  const auto lines = text_lines(csv);
  REQUIRE(!lines.empty());
  const auto header = csv_fields(lines[0]);
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = csv_fields(lines[i]);
    REQUIRE(f.size() == header.size());
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < f.size(); ++c) row[header[c]] = f[c];
    rows.push_back(std::move(row));
  }
  return rows;
}

// Row `trial` of the table's block titled `title` (the line after the block's heading).
std::string table_row(const std::string& table, const std::string& title, int trial) {
  std::size_t line = table.find(title);
  REQUIRE(line != std::string::npos);
  for (int i = 0; i < trial + 1; ++i) line = table.find('\n', line) + 1;  // the title, the heading, ...
  return table.substr(line, table.find('\n', line) - line);
}

// Mean, median and the normal 95% interval of a sample, by the textbook formulas.
struct ByHand {
  double mean = 0, median = 0, low = 0, high = 0;
};
ByHand by_hand(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const double n = double(x.size());
  ByHand h;
  for (double v : x) h.mean += v / n;
  const std::size_t m = x.size() / 2;
  h.median = x.size() % 2 ? x[m] : (x[m - 1] + x[m]) / 2;
  double ss = 0;
  for (double v : x) ss += (v - h.mean) * (v - h.mean);
  const double half = x.size() > 1 ? 1.96 * std::sqrt(ss / (n - 1)) / std::sqrt(n) : 0;
  h.low = h.mean - half, h.high = h.mean + half;
  return h;
}

}  // namespace

TEST_CASE("every counter a world declares is summarised per trial, in the CSV and the table") {
  const ExperimentResult r = run_experiment(counting_config());
  // "steps" is the host's own measure (the steps columns); the others are recorded in order.
  REQUIRE(r.counters == std::vector<std::string>{"errors", "cell", "in-cul"});
  const std::string csv = results_csv(r);
  const std::string head = csv.substr(0, csv.find('\n'));
  CHECK(head == std::string(kResultsCsvHeader) +
                    ",cell_mean,cell_median,cell_ci95_low,cell_ci95_high,"
                    "in-cul_mean,in-cul_median,in-cul_ci95_low,in-cul_ci95_high");
  const auto rows = rows_of(csv);
  REQUIRE(rows.size() == 2 * 3 * 3);
  const std::string table = results_table(r);
  bool differ = false;  // some counter differs between the animats of a trial
  std::size_t row = 0;
  for (std::size_t a = 0; a < 2; ++a)
    for (std::size_t g = 0; g < 3; ++g)
      for (std::uint32_t t = 0; t < 3; ++t, ++row) {
        INFO("agent " << a << " group " << g << " trial " << t + 1);
        for (const auto& [k, name] : {std::pair<std::size_t, std::string>{0, "errors"}, {1, "cell"}, {2, "in-cul"}}) {
          std::vector<double> x;
          for (const AnimatRun& run : r.runs[a][g]) {
            const std::uint64_t v = run.counters[t][k];
            // What each counter is: in-cul 0 or 1, both 0 and the cell the last at the end.
            if (name == "in-cul") CHECK(v <= 1);
            if (name == "cell") CHECK(v <= 5);
            if (run.reached[t] && name != "errors") CHECK(v == (name == "cell" ? 5u : 0u));
            if (name == "errors") CHECK(v == run.errors[t]);
            x.push_back(double(v));
          }
          differ |= *std::min_element(x.begin(), x.end()) != *std::max_element(x.begin(), x.end());
          const ByHand want = by_hand(x);
          const Spread& got = r.stats[a][g][t].counters[k];
          CHECK(got.mean == Approx(want.mean));
          CHECK(got.median == want.median);
          CHECK(got.ci_low == Approx(want.low).margin(1e-9));
          CHECK(got.ci_high == Approx(want.high).margin(1e-9));
          CHECK(rows[row].at(name + "_mean") == fixed("%.4f", want.mean));
          CHECK(rows[row].at(name + "_median") == fixed("%.1f", want.median));
          CHECK(rows[row].at(name + "_ci95_low") == fixed("%.4f", want.low));
          CHECK(rows[row].at(name + "_ci95_high") == fixed("%.4f", want.high));
        }
      }
  CHECK(differ);
  // The table: a block per counter without a column of the first part, per agent.
  for (const char* agent : {"srse", "q"})
    for (const char* name : {"cell", "in-cul"})
      CHECK(table.find(std::string(agent) + " animats, mean " + name + " per trial (the world's counter)\n") !=
            std::string::npos);
  // Each block's rows: per group, the counter's mean over the animats, two decimals.
  for (std::size_t a = 0; a < 2; ++a)
    for (const auto& [k, name] : {std::pair<std::size_t, std::string>{1, "cell"}, {2, "in-cul"}})
      for (std::uint32_t t = 0; t < 3; ++t) {
        std::string want = fixed("%5.0f", t + 1);
        for (std::size_t g = 0; g < 3; ++g) {
          std::vector<double> x;
          for (const AnimatRun& run : r.runs[a][g]) x.push_back(double(run.counters[t][k]));
          want += fixed(" %20.2f", by_hand(x).mean);
        }
        CHECK(table_row(table, std::string(a == 0 ? "srse" : "q") + " animats, mean " + name, int(t + 1)) == want);
      }
}

TEST_CASE("a world whose counters are errors and steps has no new columns") {
  ExperimentConfig c = counting_config();
  c.world_params.clear();  // errors and steps only: tolman-honzik's tmaze declares the same
  c.animats = 2;
  const ExperimentResult r = run_experiment(c);
  CHECK(r.counters == std::vector<std::string>{"errors"});
  const std::string csv = results_csv(r);
  CHECK(csv.substr(0, csv.find('\n')) == kResultsCsvHeader);
  CHECK(results_table(r).find("per trial (the world's counter)") == std::string::npos);
}

TEST_CASE("per-animat rows: one per agent, group, animat and trial, agreeing with the summary") {
  const ExperimentResult r = run_experiment(counting_config());
  const auto rows = rows_of(per_animat_csv(r));
  const std::string text = per_animat_csv(r);
  CHECK(text.substr(0, text.find('\n')) == "agent,group,animat,trial,steps,reached,errors,cell,in-cul,choice,route");
  REQUIRE(rows.size() == 2 * 3 * 5 * 3);  // agents x groups x animats x trials
  // Per (agent, group, trial): the mean of its rows' steps and counters is the summary's.
  std::map<std::string, std::vector<double>> samples;
  std::map<std::string, int> animats_seen;
  for (const auto& row : rows) {
    const std::string key = row.at("agent") + "/" + row.at("group") + "/" + row.at("trial");
    for (const char* m : {"steps", "reached", "errors", "cell", "in-cul"}) samples[key + "/" + m].push_back(std::stod(row.at(m)));
    ++animats_seen[key];
    CHECK(row.at("choice").empty());  // no routes in this world
    CHECK(row.at("route").empty());
  }
  for (const auto& summary : rows_of(results_csv(r))) {
    const std::string key = summary.at("agent") + "/" + summary.at("group") + "/" + summary.at("trial");
    INFO(key);
    CHECK(animats_seen[key] == 5);
    CHECK(summary.at("mean") == fixed("%.4f", by_hand(samples[key + "/steps"]).mean));
    CHECK(summary.at("median") == fixed("%.1f", by_hand(samples[key + "/steps"]).median));
    CHECK(summary.at("reached_fraction") == fixed("%.4f", by_hand(samples[key + "/reached"]).mean));
    for (const char* m : {"errors", "cell", "in-cul"})
      CHECK(summary.at(std::string(m) + "_mean") == fixed("%.4f", by_hand(samples[key + "/" + m]).mean));
  }
}

TEST_CASE("routes: per-animat choice and arrival, their shares in the CSV and the table") {
  ExperimentConfig c;
  c.name = "detour";
  c.world_file = (test::source_dir() / "worlds" / "latent-33-detour.maze").string();
  c.groups = latent_learning_groups(2);
  c.animats = 4;
  c.trials = 3;
  c.max_steps = 400;
  const ExperimentResult r = run_experiment(c);
  REQUIRE(r.routes == std::vector<std::string>{"path1", "path2", "path3"});
  const auto animat_rows = rows_of(per_animat_csv(r));
  REQUIRE(animat_rows.size() == 3 * 4 * 3);
  std::map<std::string, double> choice, arrival;  // "group/trial/route" -> share by hand
  for (const auto& row : animat_rows) {
    const std::string key = row.at("group") + "/" + row.at("trial") + "/";
    if (!row.at("choice").empty()) choice[key + row.at("choice")] += 0.25;
    if (!row.at("route").empty()) arrival[key + row.at("route")] += 0.25;
    if (row.at("reached") == "0") CHECK(row.at("route").empty());
  }
  const std::string table = results_table(r);
  CHECK(table.find("srse animats, first choice by route, % of animats (path1/path2/path3)\n") != std::string::npos);
  CHECK(table.find("srse animats, route of arrival, % of animats (path1/path2/path3)\n") != std::string::npos);
  std::map<std::string, std::string> choice_cells, arrival_cells;  // "trial" -> the row's cells
  for (const auto& s : rows_of(results_csv(r))) {
    const std::string key = s.at("group") + "/" + s.at("trial") + "/";
    std::string choices, arrivals;
    for (const char* route : {"path1", "path2", "path3"}) {
      CHECK(s.at(std::string("choice_") + route) == fixed("%.4f", choice[key + route]));
      CHECK(s.at(std::string("arrival_") + route) == fixed("%.4f", arrival[key + route]));
      choices += (choices.empty() ? "" : "/") + fixed("%.0f", 100 * choice[key + route]);
      arrivals += (arrivals.empty() ? "" : "/") + fixed("%.0f", 100 * arrival[key + route]);
    }
    choice_cells[s.at("trial")] += " " + std::string(20 - choices.size(), ' ') + choices;
    arrival_cells[s.at("trial")] += " " + std::string(20 - arrivals.size(), ' ') + arrivals;
  }
  for (int t = 1; t <= 3; ++t) {
    CHECK(table_row(table, "first choice by route", t) == fixed("%5.0f", t) + choice_cells[std::to_string(t)]);
    CHECK(table_row(table, "route of arrival", t) == fixed("%5.0f", t) + arrival_cells[std::to_string(t)]);
  }
}

namespace {

const std::string kProtocol =
    "[experiment]\nworld = counting-6.world\n"
    "[group g]\n"
    "[phase 1..1]\nmeasure = steps, errors\n"  // line 5
    "[phase 2..last]\nmeasure = cell\n";

}  // namespace

TEST_CASE("measure = in a phase selects the summaries its trials report") {
  const ProtocolSpec spec = parse_protocol_file(kProtocol, "m.protocol");
  ExperimentConfig c = counting_config();
  c.groups = protocol_groups(spec, 3, c.animats, std::nullopt);
  REQUIRE(c.groups[0].phases[0].measure == std::vector<std::string>{"steps", "errors"});
  CHECK(measured(c.groups[0], 1, "errors"));
  CHECK_FALSE(measured(c.groups[0], 1, "cell"));
  CHECK(measured(c.groups[0], 3, "cell"));
  CHECK_FALSE(measured(c.groups[0], 3, "steps"));
  const ExperimentResult r = run_experiment(c);
  const auto rows = rows_of(results_csv(r));
  REQUIRE(rows.size() == 2 * 3);
  for (const auto& row : rows) {
    const bool first = row.at("trial") == "1";
    INFO("agent " << row.at("agent") << " trial " << row.at("trial"));
    for (const char* column : {"mean", "median", "ci95_low", "p2_5", "optimal_fraction", "errors_mean", "errors_ci95_high"})
      CHECK(row.at(column).empty() != first);
    for (const char* column : {"cell_mean", "cell_median", "cell_ci95_high"}) CHECK(row.at(column).empty() == first);
    CHECK(row.at("in-cul_mean").empty());  // in no phase's list
    CHECK(!row.at("reached_fraction").empty());  // always there
    CHECK(row.at("animats") == "5");
  }
  // The table: "-" for a measure the trial's phase leaves out.
  const std::string table = results_table(r);
  CHECK(table.find("\n    2            -") != std::string::npos);
  // Per-animat rows keep every measure of every trial.
  for (const auto& row : rows_of(per_animat_csv(r))) CHECK(!row.at("steps").empty());
}

TEST_CASE("measure = refusals name the file and line, before any run") {
  const auto refusal = [](const std::string& text) {
    try {
      (void)parse_protocol_file(text, "m.protocol");
    } catch (const ProtocolError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string head = "[experiment]\nworld = w\n[group g]\n[phase 1..last]\n";
  CHECK(refusal(head + "measure =\n") ==
        "m.protocol:5: measure: expected steps, a counter of the world, choice or arrival");
  CHECK(refusal(head + "measure = steps, cell steps\n") == "m.protocol:5: measure: 'steps' given twice");
  CHECK(refusal(head + "measure = steps\nmeasure = cell\n") == "m.protocol:6: measure given twice in this section");
  // A name the world does not have: refused when the world is opened, before any animat runs.
  ProtocolSpec spec = parse_protocol_file(head + "measure = steps, bumps\n", "m.protocol");
  ExperimentConfig c = counting_config();
  c.groups = protocol_groups(spec, 3, c.animats, std::nullopt);
  std::size_t calls = 0;
  const std::string why = "m.protocol:4: g, phase 1: measure: 'bumps' is not a measure of " + counting_world() +
                          " (steps, errors, cell, in-cul)";
  CHECK_THROWS_WITH(run_experiment(c, [&](std::size_t, std::size_t) { ++calls; }), why);
  CHECK_THROWS_WITH(check_experiment_world(c), why);
  CHECK(calls == 0);
  // choice and arrival are measures of a world with routes only.
  spec = parse_protocol_file(head + "measure = choice\n", "m.protocol");
  c.groups = protocol_groups(spec, 3, c.animats, std::nullopt);
  CHECK_THROWS_WITH(run_experiment(c), "m.protocol:4: g, phase 1: measure: 'choice' is not a measure of " +
                                           counting_world() + " (steps, errors, cell, in-cul)");
  c.world_file = (test::source_dir() / "worlds" / "latent-33-detour.maze").string();
  c.plugin.clear();
  c.world_params.clear();
  c.animats = 1;
  c.trials = 3;
  CHECK_NOTHROW(run_experiment(c));
}
