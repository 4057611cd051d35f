// bench/summary_reporter.hpp — the Google Benchmark reporter the srse benchmarks print their
// summaries from: it passes every run to the usual display reporter and keeps, per benchmark,
// its CPU time per iteration and its counters (the median when runs are repeated).
#pragma once

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace srse::bench {

/// One benchmark's figures: CPU time per iteration in ns (the median when runs are repeated)
/// and its counters.
struct Figure {
  double cpu_ns = 0.0;
  benchmark::UserCounters counters;
};

/// Passes every run to the usual display reporter and keeps each benchmark's Figure, by its
/// full run name (with "/iterations:N" for a benchmark of fixed iterations).
class SummaryReporter : public benchmark::BenchmarkReporter {
 public:
  explicit SummaryReporter(benchmark::BenchmarkReporter* display) : display_(display) {}
  bool ReportContext(const Context& context) override { return display_->ReportContext(context); }
  void ReportRuns(const std::vector<Run>& runs) override {
    display_->ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type == Run::RT_Aggregate && !median) continue;
      const std::string name = r.run_name.str();
      // A repeated benchmark reports its repetitions, then its aggregates: the median wins.
      if (!median && figures_.count(name) > 0) continue;
      figures_[name] = Figure{r.GetAdjustedCPUTime() * 1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit),
                              r.counters};
    }
  }
  void Finalize() override { display_->Finalize(); }
  const Figure* find(const std::string& name) const {
    auto it = figures_.find(name);
    return it == figures_.end() ? nullptr : &it->second;
  }

 private:
  benchmark::BenchmarkReporter* display_;
  std::map<std::string, Figure> figures_;
};

inline double counter(const Figure& f, const char* name) {
  auto it = f.counters.find(name);
  return it == f.counters.end() ? 0.0 : it->second.value;
}

}  // namespace srse::bench
