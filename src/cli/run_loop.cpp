#include "cli/run_loop.hpp"

#include <optional>

#include "io/replay.hpp"
#include "io/results.hpp"
#include "run/world_calls.hpp"

namespace srse::cli {

void print_trial_header(bool management, bool knowledge) {
  std::printf("%6s %8s %11s %6s %-10s %9s", "trial", "steps", "hypotheses", "signs", "mode",
              "valenced");
  if (management)
    std::printf(" %8s %7s %9s %6s %9s %7s", "reliable", "partial", "at-chance", "differ",
                "discarded", "evicted");
  if (knowledge) std::printf(" %9s", "knowledge");
  std::printf("\n");
}

void print_trial_line(const TrialResult& r, bool management, Animat& animat,
                      const std::optional<Knowledge>& knowledge) {
  std::printf("%6llu %8llu %11zu %6zu %-10s %9llu", static_cast<unsigned long long>(r.trial),
              static_cast<unsigned long long>(r.steps), r.hypotheses, r.signs,
              r.mode_summary().c_str(),
              static_cast<unsigned long long>(r.steps_by_mode[int(Mode::kValenced)]));
  if (management)
    std::printf(" %8zu %7zu %9zu %6llu %9llu %7llu", r.reliable, r.partial, r.at_chance,
                static_cast<unsigned long long>(r.differentiated),
                static_cast<unsigned long long>(r.discarded), static_cast<unsigned long long>(r.evicted));
  if (knowledge) std::printf(" %8.1f%%", 100.0 * knowledge->share());
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  animat.calls().counters(counters, animat.agent().step());  // through the host's checks
  std::string counts;
  for (const auto& [name, value] : counters)
    counts += (counts.empty() ? "  " : ", ") + name + " " + std::to_string(value);
  std::printf("%s%s\n", counts.c_str(), r.reached_end ? "" : "  (step cap)");
}

namespace {

// Steps per trial over the run, split by whether the trial was rewarded.
struct TrialStatistics {
  double sum_all = 0, sum_goal = 0, sum_free = 0;
  std::uint64_t n_all = 0, n_goal = 0, n_free = 0, capped = 0;

  void add(const TrialResult& r, bool rewarded) {
    sum_all += double(r.steps);
    (rewarded ? sum_goal : sum_free) += double(r.steps);
    ++n_all;
    ++(rewarded ? n_goal : n_free);
    if (!r.reached_end) ++capped;
  }
  void print() const {
    if (n_all == 0) return;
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
};

// The run's events go through here: recorded once recording has begun, applied directly before.
class EventSink {
 public:
  EventSink(Animat& animat, const RunLoopOptions& o) : animat_(animat), o_(o) {
    // Resuming mid-trial: the recording starts here, from the state as it is.
    if (!o.record_path.empty() && animat.in_trial() && animat.trials_done() + 1 >= o.record_from_trial)
      recorder_.emplace(o.run, animat, o.record_path, o.record_seek_budget);
  }
  void begin_trial(std::uint64_t t) {
    if (!o_.record_path.empty() && !recorder_ && t >= o_.record_from_trial)
      recorder_.emplace(o_.run, animat_, o_.record_path, o_.record_seek_budget);
    ReplayEvent e;
    e.kind = EventKind::kBeginTrial;
    e.spec = trial_spec(o_.run, t);
    apply(e);
  }
  void apply(const ReplayEvent& e) {
    if (recorder_) recorder_->apply(animat_, e);
    else apply_event(animat_, e);
  }
  // Writes the replay, or says why there is none.
  void finish(bool stopped) {
    if (recorder_) {
      recorder_->write(animat_);
      std::printf("recorded %zu events to %s\n", recorder_->size(), o_.record_path.c_str());
    } else if (!o_.record_path.empty() && stopped) {
      std::fprintf(stderr, "srse: %s: nothing recorded: the run stopped before trial %llu began\n",
                   o_.record_path.c_str(), static_cast<unsigned long long>(o_.record_from_trial));
    } else if (!o_.record_path.empty()) {
      std::fprintf(stderr, "srse: %s: nothing recorded: no trial was left to run (%llu of %llu "
                   "trials were done)\n", o_.record_path.c_str(),
                   static_cast<unsigned long long>(animat_.trials_done()),
                   static_cast<unsigned long long>(o_.run.trials));
    }
  }

 private:
  Animat& animat_;
  const RunLoopOptions& o_;
  std::optional<ReplayRecorder> recorder_;
};

// The poses of every reset() and act() of the run, read through WorldCalls and its checks.
class TrajectoryRecorder {
 public:
  TrajectoryRecorder(Animat& animat, const RunLoopOptions& o)
      : calls_(animat.calls()), geometry_(calls_.geometry(animat.agent().step())),
        trajectory_(geometry_, "srse run " + animat.world().info().world_name + ", seed " +
                                   std::to_string(o.run.seed) + ": the robot's path") {}
  /// After a trial's reset() (`step` 0) or its step-th act().
  void add(const Animat& animat) {
    const TrialResult& trial = animat.trial_result();
    if (trial.steps == 0) last_t_.reset();  // a new trial: t starts again
    // The agent step of the reset() or act() whose poses these are, as its own error says it:
    // the perception that followed it has counted one more.
    calls_.poses(poses_, geometry_, last_t_, animat.agent().step() - 1);
    for (std::size_t i = 0; i < poses_.size(); ++i) trajectory_.add(trial.trial, trial.steps, i, poses_[i]);
  }
  void write(const RunLoopOptions& o) const {
    const auto files = write_trajectory(trajectory_, o.trajectory_path, o.plot);
    std::printf("wrote %zu poses to %s%s%s\n", trajectory_.size(), files[0].c_str(),
                files.size() > 2 ? " and its plot " : "", files.size() > 2 ? files[2].c_str() : "");
  }

 private:
  WorldCalls calls_;
  Geometry geometry_;
  Trajectory trajectory_;
  std::optional<double> last_t_;
  std::vector<Pose> poses_;
};

// --knowledge: the measure at each trial's end, and the first trial it was complete.
class KnowledgeProgress {
 public:
  KnowledgeProgress(std::shared_ptr<World> copy, std::uint64_t seed) : copy_(std::move(copy)), seed_(seed) {}

  std::optional<Knowledge> measure(const Animat& animat) {
    if (!copy_) return std::nullopt;
    // The table is made anew each time, from the world's state now, on the copy alone.
    const auto table = enumerate_transitions(*copy_, seed_, animat.world().save());
    if (!table) {
      unavailable_ = true;
      return Knowledge{};
    }
    const Knowledge k = measure_knowledge(animat.agent(), copy_->info().tokens, *table,
                                          animat.agent().params().reliable_rate);
    last_ = k;
    if (k.total > 0 && k.known == k.total && !complete_at_)
      complete_at_ = std::pair{animat.trial_result().trial, animat.agent().step()};
    return k;
  }
  void print() const {
    if (!copy_) return;
    if (unavailable_) {
      std::printf("knowledge: not measured (the world offers no true state, or more than %zu states)\n",
                  kMaxKnowledgeStates);
      return;
    }
    std::printf("knowledge: %zu of %zu transitions at the end", last_.known, last_.total);
    if (complete_at_)
      std::printf("; all known first at the end of trial %llu (agent step %llu)",
                  static_cast<unsigned long long>(complete_at_->first),
                  static_cast<unsigned long long>(complete_at_->second));
    std::printf("\n");
  }

 private:
  std::shared_ptr<World> copy_;
  std::uint64_t seed_;
  Knowledge last_;
  bool unavailable_ = false;
  std::optional<std::pair<std::uint64_t, std::uint64_t>> complete_at_;
};

}  // namespace

void check_trajectory(const Animat& animat, const std::string& world_file) {
  if (!is_metric(animat.calls().geometry(animat.agent().step())))
    throw std::runtime_error("--trajectory: " + world_file + ": the world has no metric geometry");
}

int run_loop(Animat& animat, const RunLoopOptions& o) {
  static const ReplayEvent kModelStep{};  // a step the model chooses: made once, not per step
  const RunConfig& run = o.run;
  EventSink events(animat, o);
  auto checkpoint = [&] {
    if (!run.checkpoint_path.empty())
      write_checkpoint(run.checkpoint_path, encode_checkpoint(run, animat));
  };
  std::optional<TrajectoryRecorder> trajectory;
  if (!o.trajectory_path.empty()) trajectory.emplace(animat, o);
  TrialStatistics stats;
  KnowledgeProgress knowledge(o.knowledge_world, run.seed);
  bool stopped = false;
  while (!stopped) {
    if (!animat.in_trial()) {
      if (animat.trials_done() >= run.trials) break;
      events.begin_trial(animat.trials_done() + 1);
      if (trajectory) trajectory->add(animat);
    } else if (animat.trial_over()) {
      const bool rewarded = animat.trial_spec().rewarded;
      ReplayEvent e;
      e.kind = EventKind::kEndTrial;
      events.apply(e);
      stats.add(animat.trial_result(), rewarded);
      const std::optional<Knowledge> known = knowledge.measure(animat);
      if (!o.quiet)
        print_trial_line(animat.trial_result(), animat.agent().params().keeps_statistics(), animat, known);
    } else {
      events.apply(kModelStep);
      if (trajectory) trajectory->add(animat);
      const Step step = animat.agent().step();
      if (run.checkpoint_every != 0 && step % run.checkpoint_every == 0) checkpoint();
      stopped = o.stop_at != 0 && step >= o.stop_at;
    }
  }
  stats.print();
  knowledge.print();
  checkpoint();  // the final (or stopping) state, whenever a checkpoint file was given
  if (stopped)
    std::printf("stopped at agent step %llu in trial %llu%s%s\n",
                static_cast<unsigned long long>(animat.agent().step()),
                static_cast<unsigned long long>(animat.trials_done() + (animat.in_trial() ? 1 : 0)),
                run.checkpoint_path.empty() ? "" : "; resume with: srse resume ",
                run.checkpoint_path.c_str());
  events.finish(stopped);
  if (trajectory) trajectory->write(o);
  std::printf("hypotheses: %zu, signs: %zu, final state hash: %016llx\n",
              animat.agent().hypotheses().size(), animat.agent().signs().size(),
              static_cast<unsigned long long>(animat.state_hash()));
  return 0;
}

}  // namespace srse::cli
