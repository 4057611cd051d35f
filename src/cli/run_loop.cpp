#include "cli/run_loop.hpp"

#include <optional>

#include "io/replay.hpp"

namespace srse::cli {

void print_trial_header() {
  std::printf("%6s %8s %11s %6s %-10s %9s\n", "trial", "steps", "hypotheses", "signs", "mode",
              "valenced");
}

void print_trial_line(const TrialResult& r) {
  std::printf("%6llu %8llu %11zu %6zu %-10s %9llu%s\n", static_cast<unsigned long long>(r.trial),
              static_cast<unsigned long long>(r.steps), r.hypotheses, r.signs,
              r.mode_summary().c_str(),
              static_cast<unsigned long long>(r.steps_by_mode[int(Mode::kValenced)]),
              r.reached_end ? "" : "  (step cap)");
}

int run_loop(Animat& animat, const RunLoopOptions& o) {
  const RunConfig& run = o.run;
  std::optional<ReplayRecorder> recorder;
  auto apply = [&](ReplayEvent e) {
    return recorder ? recorder->apply(animat, std::move(e)) : apply_event(animat, e);
  };
  auto checkpoint = [&] {
    if (!run.checkpoint_path.empty())
      write_checkpoint(run.checkpoint_path, encode_checkpoint(run, animat));
  };
  // Resuming mid-trial: the recording starts here, from the state as it is.
  if (!o.record_path.empty() && animat.in_trial() && animat.trials_done() + 1 >= o.record_from_trial)
    recorder.emplace(run, animat, o.record_checkpoint_every);
  double sum_all = 0, sum_goal = 0, sum_free = 0;
  std::uint64_t n_all = 0, n_goal = 0, n_free = 0, capped = 0;
  bool stopped = false;
  while (true) {
    if (!animat.in_trial()) {
      if (animat.trials_done() >= run.trials) break;
      const std::uint64_t t = animat.trials_done() + 1;
      if (!o.record_path.empty() && !recorder && t >= o.record_from_trial)
        recorder.emplace(run, animat, o.record_checkpoint_every);
      ReplayEvent e;
      e.kind = EventKind::kBeginTrial;
      e.spec = trial_spec(run, t);
      apply(std::move(e));
    } else if (animat.trial_over()) {
      ReplayEvent e;
      e.kind = EventKind::kEndTrial;
      const bool rewarded = animat.trial_spec().rewarded;
      apply(std::move(e));
      const TrialResult& r = animat.trial_result();
      sum_all += double(r.steps);
      (rewarded ? sum_goal : sum_free) += double(r.steps);
      ++n_all;
      ++(rewarded ? n_goal : n_free);
      if (!r.reached_end) ++capped;
      if (!o.quiet) print_trial_line(r);
    } else {
      apply(ReplayEvent{});
      const Step step = animat.agent().step();
      if (run.checkpoint_every != 0 && step % run.checkpoint_every == 0) checkpoint();
      if (o.stop_at != 0 && step >= o.stop_at) {
        stopped = true;
        break;
      }
    }
  }
  if (n_all > 0) {
    std::printf("mean steps per trial: %.2f over %llu trials", sum_all / double(n_all),
                static_cast<unsigned long long>(n_all));
    if (n_free > 0 && n_goal > 0)
      std::printf("; without goal %.2f (%llu), with goal %.2f (%llu)", sum_free / double(n_free),
                  static_cast<unsigned long long>(n_free), sum_goal / double(n_goal),
                  static_cast<unsigned long long>(n_goal));
    if (capped > 0)
      std::printf("; %llu trial(s) hit --max-steps", static_cast<unsigned long long>(capped));
    std::printf("\n");
  }
  checkpoint();  // the final (or stopping) state, whenever a checkpoint file was given
  if (stopped) {
    std::printf("stopped at agent step %llu in trial %llu%s%s\n",
                static_cast<unsigned long long>(animat.agent().step()),
                static_cast<unsigned long long>(animat.trials_done() + (animat.in_trial() ? 1 : 0)),
                run.checkpoint_path.empty() ? "" : "; resume with: srse resume ",
                run.checkpoint_path.c_str());
  }
  if (recorder) {
    recorder->write(o.record_path, animat);
    std::printf("recorded %zu events to %s\n", recorder->size(), o.record_path.c_str());
  } else if (!o.record_path.empty()) {
    if (stopped)
      std::fprintf(stderr, "srse: %s: nothing recorded: the run stopped before trial %llu began\n",
                   o.record_path.c_str(), static_cast<unsigned long long>(o.record_from_trial));
    else
      std::fprintf(stderr, "srse: %s: nothing recorded: no trial was left to run (%llu of %llu "
                   "trials were done)\n", o.record_path.c_str(),
                   static_cast<unsigned long long>(animat.trials_done()),
                   static_cast<unsigned long long>(run.trials));
  }
  std::printf("hypotheses: %zu, signs: %zu, final state hash: %016llx\n",
              animat.agent().hypotheses().size(), animat.agent().signs().size(),
              static_cast<unsigned long long>(animat.state_hash()));
  return 0;
}

}  // namespace srse::cli
