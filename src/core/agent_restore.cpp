// core/agent_restore.cpp — an agent from its saved state: every field a state gave is checked
// against the ones it depends on, and the indices are built from them. Each component checks
// its own fields (restore_loaded, check_loaded) in the order of what they refer to: parameters,
// signs, hypotheses, then what names signs and hypotheses.
#include "core/agent.hpp"

#include <stdexcept>
#include <string>

namespace srse {

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

template <class T>
void check_ids(const std::vector<T>& ids, std::size_t limit, const char* what) {
  for (T id : ids)
    if (id >= limit) bad(std::string(what) + " out of range");
}

}  // namespace

void Agent::restore_loaded() {
  // (On a running agent this would rebuild its store from nothing.)
  if (!loading_pending_.made()) throw std::logic_error("loaded: the agent was not read from a saved state");
  params_ = checked(params_);
  check_costs(response_cost_);
  const std::uint32_t max_lag = params_.trace_length;
  const std::size_t responses = response_cost_.size();
  signs_.restore_loaded(max_lag);
  const std::size_t n_signs = signs_.size();
  store_.restore_loaded({n_signs, responses, max_lag});
  goals_.check_loaded(n_signs);
  for (const BehaviourRule& r : rules_)
    if (r.sign >= n_signs || r.response >= responses) bad("behaviour rule out of range");
  trace_.restore_loaded(params_.trace_length, step_, signs_, responses);
  dpm_.restore_loaded(store_, response_cost_, n_signs, dpm_signs());
  if (dpm_goal_ != kNone && dpm_goal_ >= n_signs) bad("DPM goal out of range");
  restore_pending();
  check_per_sign();
  check_events();
  manager_.check_loaded(store_, signs_, responses, params_.creation_delays.size(), max_lag);
  fallback_.check_loaded(store_, n_signs, step_);
}

// The predictions awaiting validation go back to the ring of the saved trace length.
void Agent::restore_pending() {
  due_.assign(params_.trace_length + 1, {});
  const std::vector<std::pair<Step, HypothesisId>> pending = loading_pending_.take();
  Step last_due = step_;
  for (const auto& [due, h] : pending) {
    if (due < last_due || due >= step_ + due_.size()) bad("pending prediction due out of range");
    for (const Due& d : due_bucket(due))
      if (d.id == h) bad("a pending prediction appears twice");
    if (h >= store_.id_end() || !store_.alive(h)) bad("pending prediction hypothesis out of range");
    last_due = due;
    due_bucket(due).push_back(Due{h, store_.location(h)});
  }
}

void Agent::check_per_sign() const {
  if (best_level_.size() > signs_.size() || predicted_at_.size() != best_level_.size() ||
      active_at_.size() != best_level_.size())
    bad("per-sign arrays do not match the signs");
  // Validation asks active_ whether a sign is active now (core/agent.cpp); that equals asking
  // active_at_ only if no sign was active at a step not yet perceived.
  for (Step at : active_at_)
    if (at > step_) bad("a sign's last activity is after the current step");
  if (in_step_ && (trace_.size() == 0 || trace_.back(0).step + 1 != step_))
    bad("mid-step state without the current step's trace");
}

// This step's events name tokens, signs and live hypotheses.
void Agent::check_events() const {
  const std::size_t n_hyps = store_.id_end();
  const auto live = [&](HypothesisId h) { return store_.alive(h); };
  check_ids(tokens_, signs_.token_count(), "current token");
  check_ids(active_, active_at_.size(), "active sign");
  check_ids(novel_, signs_.size(), "novel sign");
  check_ids(created_, n_hyps, "created hypothesis");
  check_ids(predicted_now_, n_hyps, "prediction");
  for (HypothesisId h : created_) if (!live(h)) bad("created hypothesis is not live");
  for (HypothesisId h : predicted_now_) if (!live(h)) bad("prediction of a hypothesis not live");
  for (const Corroboration& c : corroborations_)
    if (c.hypothesis >= n_hyps || !live(c.hypothesis)) bad("corroboration out of range");
}

}  // namespace srse
