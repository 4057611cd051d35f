#include "core/agent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace srse {

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::kExploring: return "exploring";
    case Mode::kRule: return "rule";
    case Mode::kValenced: return "valenced";
    case Mode::kOperator: return "operator";
  }
  return "?";
}

// Parameters are checked before any member is sized from them (trace_length sizes the rings).
Params Agent::checked(Params p) {
  if (auto why = p.validate(); !why.empty()) throw std::invalid_argument(why);
  return p;
}

void Agent::check_costs(const std::vector<double>& response_cost) {
  if (response_cost.empty()) throw std::invalid_argument("responses: a world needs at least one");
  for (double c : response_cost)
    if (!(c > 0.0) || !std::isfinite(c))
      throw std::invalid_argument("responses: every response cost must be finite and > 0");
}

namespace {
// `to` = `from` for the few ids of one perception, into the capacity `to` has kept: the step
// loop copies three such lists, and for one to three ids vector's assignment (and the memmove
// a copy loop becomes) costs several times the copy. One id (one token, one sign) is the
// common case of a grid world: a store where `to` already holds one, else one push_back.
inline void copy_ids(std::vector<std::uint32_t>& to, const std::vector<std::uint32_t>& from) {
  if (from.size() == 1 && to.size() == 1) {
    to[0] = from[0];
    return;
  }
  to.clear();
  if (from.size() == 1) {
    to.push_back(from[0]);
    return;
  }
  for (const std::uint32_t id : from) to.push_back(id);
}
}  // namespace

Agent::Agent(Params params, std::vector<double> response_cost, std::uint64_t seed)
    : params_(checked(std::move(params))),
      response_cost_(std::move(response_cost)),
      rng_(seed, kAgentStream),
      trace_(params_.trace_length),
      due_(params_.trace_length + 1) {
  check_costs(response_cost_);
}

void Agent::set_params(Params params) {
  if (auto why = params_.change_problem(params); !why.empty()) throw std::invalid_argument(why);
  params_ = checked(std::move(params));
}

void Agent::start_trial() {
  trace_.clear();
  for (auto& bucket : due_) bucket.clear();
  in_step_ = false;
  corroborations_.clear();
  created_.clear();
  predicted_now_.clear();
  novel_.clear();
  active_.clear();
  // A trial is a goal episode of its own (the protocol asserts its goal anew).
  fallback_.clear();
}

void Agent::perceive(const std::vector<TokenId>& tokens) {
  const Step n = step_;
  // Cleared however perceive() ends (a throw included), so no saved state has it set.
  struct Perceiving {
    bool& flag;
    explicit Perceiving(bool& f) : flag(f) { flag = true; }
    ~Perceiving() { flag = false; }
  } perceiving(perceiving_);
  copy_ids(tokens_, tokens);
  if (!std::is_sorted(tokens_.begin(), tokens_.end())) std::sort(tokens_.begin(), tokens_.end());
  tokens_.erase(std::unique(tokens_.begin(), tokens_.end()), tokens_.end());

  // Novelty: every token seen for the first time makes its one-token sign (paper §2.3).
  signs_.cover_perceived();
  novel_.clear();
  for (TokenId t : tokens_) {
    if (t >= signs_.token_count()) throw std::out_of_range("perceive: token was never interned");
    if (!signs_.first_perceived(t)) continue;
    SignId s = signs_.token_sign(t);
    if (s == kNone) s = signs_.make_sign({t});
    novel_.push_back(s);
  }
  std::sort(novel_.begin(), novel_.end());
  grow_per_sign();
  // Ids removed at the last perception may now name new hypotheses (its events are gone).
  store_.release_removed();
  manager_.begin_perception();

  // Without temporal tokens the world's tokens activate the signs themselves.
  signs_.activate(signs_.temporal_tokens().empty() ? tokens_ : derive_temporal_tokens(n), active_);
  for (SignId s : active_) active_at_[s] = n + 1;
  if (params_.keeps_statistics()) {
    manager_.count_activity(active_, signs_.size());
    if (params_.keeps_response_statistics()) count_response_statistics(n);
  }

  // decide() will read the hypotheses of the signs active now: start fetching them while
  // validation and creation work on what is already in cache.
  for (SignId s : active_) store_.prefetch(s);

  validate_predictions(n);
  if (params_.fallback) review_attempts(n);
  if (!goals_.empty()) goals_.satisfy(active_);
  create_hypotheses(n);
  if (manager_.has_decisions() || params_.max_hypotheses > 0) manage(n);

  TraceEntry& entry = trace_.push(n);
  copy_ids(entry.tokens, tokens_);
  copy_ids(entry.signs, active_);
  predicted_now_.clear();
  step_ = n + 1;
  in_step_ = true;
}

// The per-sign arrays grow together: plan() before the first perception (a hand-built graph)
// must not leave predicted_at_ and active_at_ shorter than best_level_.
void Agent::grow_per_sign_now() {
  best_level_.resize(signs_.size(), kNone);
  predicted_at_.resize(signs_.size(), 0);
  active_at_.resize(signs_.size(), 0);
}

void Agent::validate_predictions(Step n) {
  corroborations_.clear();
  due_now_.clear();
  auto& bucket = due_bucket(n);
  for (const Due& due : bucket) {
    const HypothesisId h = due.id;
    // The entry is read and written before anything that may allocate (the push_backs below),
    // so that its address is computed once.
    const HypothesisStore::Location at = store_.relocate(h, due.where);
    const OutArc& hyp = store_.at(at);
    const SignId s2 = hyp.s2;
    const std::uint32_t delay = hyp.delay;
    const double before = hyp.cm;
    // s2 is active now: active_at_[s2] == n + 1, asked of the few active signs rather than
    // of a per-sign array that a large agent's cache does not hold.
    const bool success = std::binary_search(active_.begin(), active_.end(), s2);
    double cm = before;
    if (success) {
      const bool boosted = params_.reward_boost && goals_.rewarded(s2);
      const double a = boosted ? params_.reward_alpha : params_.alpha;
      cm = cm + a * (1.0 - cm);  // eqn 2a
    } else {
      cm = cm - params_.beta * cm;  // eqn 2b
      // Below the smallest normal double Cm is zero in all but arithmetic cost: flush it, so
      // a long-failing hypothesis neither slows every step with subnormals nor leaves an arc
      // of near-infinite cost in the DPM.
      if (cm < std::numeric_limits<double>::min()) cm = 0.0;
    }
    store_.corroborate(at, cm, success);
    predicted_at_[s2] = n + 1;
    due_now_.emplace_back(s2, delay);
    corroborations_.push_back(Corroboration{h, success, before, cm});
    note_cost_change(h);
    if (params_.differentiation) judge(h, at, success, n - delay);
  }
  bucket.clear();  // validated predictions are discarded
  if (due_now_.size() > 1) std::sort(due_now_.begin(), due_now_.end());
}

double Agent::learning_probability(SignId s2) const {
  const double lambda = params_.lambda;
  if (!params_.vlpb) return lambda;
  const std::uint32_t level = best_level(s2);
  if (level == kNone) return lambda;
  return lambda + (1.0 - lambda) * params_.vlpb_gain / (1.0 + level);  // λ' (paper §4)
}

void Agent::create_hypotheses(Step n) {
  created_.clear();
  for (SignId s2 : active_) {
    const bool novel = std::binary_search(novel_.begin(), novel_.end(), s2);
    for (std::uint32_t t : params_.creation_delays) {
      // Unexpected is judged per delay: s2 was expected t steps ahead only if a prediction of
      // s2 at delay t fell due now. A prediction at another delay says nothing about what
      // happened t steps ago, so it must not take away the opportunity to learn s1 + r1 ->t s2
      // (with only t = 1 this is the per-sign test: no prediction of s2 was due).
      const bool unexpected =
          !std::binary_search(due_now_.begin(), due_now_.end(), std::make_pair(s2, t));
      if (!novel && !unexpected) continue;
      if (n < t) continue;
      const TraceEntry* past = trace_.at_step(n - t);
      if (past == nullptr || past->response == kNone) continue;
      const ResponseId r1 = past->response;
      // Only contexts that would make a new hypothesis are candidates: no duplicate is created,
      // and an opportunity with no candidate consumes no draw.
      candidates_.clear();
      for (SignId s1 : past->signs)
        if (!store_.contains(s1, r1, s2, t)) candidates_.push_back(s1);
      if (candidates_.empty()) continue;
      if (!bernoulli(rng_, learning_probability(s2))) continue;
      const auto pick = uniform_below(rng_, static_cast<std::uint32_t>(candidates_.size()));
      created_.push_back(add_hypothesis(candidates_[pick], r1, s2, t, params_.cm_initial, n));
    }
  }
}

void Agent::check_choice(const char* who, std::optional<ResponseId> operator_command,
                         std::span<const ResponseId> available) const {
  // The message is built only when there is one: this runs at every step.
  if (!in_step_) throw std::logic_error(std::string(who) + ": no perception to respond to");
  if (operator_command && *operator_command >= response_cost_.size())
    throw std::out_of_range(std::string(who) + ": operator response out of range");
  for (ResponseId r : available)
    if (r >= response_cost_.size())
      throw std::out_of_range(std::string(who) + ": available response out of range");
}

Decision Agent::select_response(std::optional<ResponseId> operator_command,
                                std::span<const ResponseId> available, Rng& rng,
                                FallbackNote* note) const {
  const Step n = step_ - 1;
  Decision d;
  if (operator_command) {
    d.response = *operator_command;
    d.mode = Mode::kOperator;
  }
  if (d.response == kNone) {
    for (const BehaviourRule& rule : rules_) {
      if (rule.sign < active_at_.size() && active_at_[rule.sign] == n + 1 &&
          rule.response < response_cost_.size()) {
        d.response = rule.response;
        d.mode = Mode::kRule;
        break;
      }
    }
  }
  // With no goal there is no map (next_dpm() gives none): no map is set aside, since making and
  // destroying one would be a good part of an exploring step.
  if (d.response == kNone && !goals_.empty()) select_valenced(available, note, d);
  if (d.response == kNone) {
    // Default exploration draws among the available responses only (the world's mask).
    d.response = uniform_among(rng, available, static_cast<std::uint32_t>(response_cost_.size()));
    d.mode = Mode::kExploring;
  }
  return d;
}

// Out of line, so that an exploring step does not make room for a map it does not set aside.
void Agent::select_valenced(std::span<const ResponseId> available, FallbackNote* note,
                            Decision& d) const {
  const Step n = step_ - 1;
  // A course whose next response no hypothesis names (response kNone) is kept by exploring.
  DynamicPolicyMap aside;
  bool setback = false;
  const DynamicPolicyMap* map = next_dpm(aside);
  const ValencedArc choice = map == nullptr ? ValencedArc{} : choose(*map, available, setback);
  if (note != nullptr) note->setback = setback;
  if (choice.arc != kNone && choice.response != kNone) {
    d.via_sign = choice.sign;
    d.via_arc = choice.arc;
    d.response = choice.response;
    d.mode = Mode::kValenced;
    if (note != nullptr && params_.fallback && !choice.course)
      note->attempt = ValencedAttempt{n, choice.arc, map->next(choice.node), n + store_[choice.arc].delay};
  }
}

Decision Agent::decide(std::optional<ResponseId> operator_command,
                       std::span<const ResponseId> available) {
  check_choice("decide", operator_command, available);  // before anything changes
  const Step n = step_ - 1;
  // The map is kept up to date at every decision, whoever chooses the response, so that it (and
  // the VLPB levels it records) is a function of the run alone; with no goal it is discarded.
  rebuild_dpm_if_needed();
  if (params_.fallback) begin_episode();
  FallbackNote note;
  const Decision d = select_response(operator_command, available, rng_, &note);
  if (params_.fallback) note_fallback(note);

  // Every hypothesis whose s1 is active and whose r1 is being performed predicts its s2.
  predicted_now_.clear();
  // The ring index of step n; n + t is `now + t`, wrapped once (t <= trace_length < ring size),
  // so the loop below needs no division per prediction.
  const std::size_t now = n % due_.size();
  for (SignId s1 : active_) {
    const std::span<const OutArc> run = store_.activated_by(s1, d.response);
    // The run's position in from(s1), carried with each prediction to its validation.
    HypothesisStore::Location at{s1, static_cast<std::uint32_t>(run.data() - store_.from(s1).data())};
    for (const OutArc& arc : run) {
      std::size_t k = now + arc.delay;
      if (k >= due_.size()) k -= due_.size();
      due_[k].push_back(Due{arc.id, at});
      store_.count_activation(at);
      predicted_now_.push_back(arc.id);
      ++at.pos;
    }
  }
  trace_.newest().response = d.response;
  // The arcs the cap keeps at the next perception: the valenced paths of the map this decision
  // was made in (that perception may drop the map, through a removal or a reused id).
  if (params_.max_hypotheses > 0) note_valenced_arcs();
  in_step_ = false;
  return d;
}

Decision Agent::next_decision(std::optional<ResponseId> operator_command,
                              std::span<const ResponseId> available) const {
  check_choice("next_decision", operator_command, available);
  Rng copy = rng_;  // the draw decide() would make, on a copy: the run's own draws are untouched
  return select_response(operator_command, available, copy, nullptr);
}

SignId Agent::make_sign(std::vector<TokenId> items) {
  if (items.empty()) throw std::invalid_argument("make_sign: a sign needs at least one token");
  for (TokenId t : items)
    if (t >= signs_.token_count()) throw std::invalid_argument("make_sign: unknown token");
  std::sort(items.begin(), items.end());
  items.erase(std::unique(items.begin(), items.end()), items.end());
  return signs_.make_sign(std::move(items));
}

void Agent::assert_goal(SignId sign, double priority, bool rewarded) {
  if (sign >= signs_.size()) throw std::out_of_range("assert_goal: unknown sign");
  goals_.assert_goal(sign, priority, rewarded);
}

bool Agent::remove_goal(SignId sign) { return goals_.remove(sign); }

HypothesisId Agent::create_hypothesis(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay,
                                      double cm) {
  if (s1 >= signs_.size() || s2 >= signs_.size() || r1 >= response_cost_.size() || delay < 1 ||
      delay > params_.trace_length)
    throw std::out_of_range("create_hypothesis: sign, response or delay out of range");
  return add_hypothesis(s1, r1, s2, delay, cm, step_);
}

HypothesisId Agent::add_hypothesis(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay,
                                   double cm, Step created, HypothesisId parent) {
  const HypothesisId h = store_.add(s1, r1, s2, delay, cm, created, parent);
  if (h == kNone) return h;
  if (params_.keeps_response_statistics()) note_chance_base(h);
  if (h < dpm_.synced()) {
    // A reused id: the map's copy of the graph does not have it where it belongs.
    dpm_.forget_graph();
    dpm_dirty_ = true;
  } else if (dpm_.built() && dpm_.reached(s2)) {
    dpm_dirty_ = true;
  }
  return h;
}

void Agent::set_cm(HypothesisId h, double cm) {
  store_.set_cm(h, cm);
  note_cost_change(h);
}

void Agent::check_built_cost(HypothesisId h) {
  const Hypothesis& hyp = store_[h];
  // An arc into a node the DPM never reached cannot matter.
  if (!dpm_.reached(hyp.s2) && !dpm_.arc_reached(h)) return;
  const double built = dpm_.built_cost(h);
  const double now = hyp.cm > 0.0 ? dpm_.arc_cost(hyp, response_cost_) : DynamicPolicyMap::kUnreached;
  if (std::isnan(built) || !(std::fabs(now - built) <= params_.dpm_rebuild_epsilon))
    dpm_dirty_ = true;
}

// What decide() does to the map first, on `map` (dpm_, or a copy of it set aside): with no
// budget, a map that is not up to date is rebuilt (repaired where that gives the same map);
// with a budget, a map that is not up to date is begun again, and a map under construction is
// advanced by one budget's worth of arcs.
void Agent::bring_up_to_date(DynamicPolicyMap& map, SignId goal, bool up_to_date) const {
  const std::uint64_t budget = params_.dpm_budget;
  if (budget == 0) {
    if (up_to_date) return;
    map.update(goal, store_, response_cost_, signs_.size(), dpm_signs());
    return;
  }
  if (!up_to_date) map.start(goal, store_, response_cost_, signs_.size(), dpm_signs());
  else if (map.complete()) return;
  map.advance(store_, response_cost_, signs_.size(), budget, dpm_signs());
}

void Agent::rebuild_dpm_if_needed() {
  const Goal* top = goals_.empty() ? nullptr : goals_.top();
  if (top == nullptr) {
    if (dpm_.built()) dpm_.clear();
    dpm_goal_ = kNone;
    return;
  }
  const bool up_to_date = dpm_up_to_date(*top);
  if (up_to_date && dpm_.complete()) return;
  bring_up_to_date(dpm_, top->sign, up_to_date);
  dpm_goal_ = top->sign;
  dpm_dirty_ = false;
  grow_per_sign();
  for (SignId s : dpm_.settled())
    if (s < best_level_.size()) best_level_[s] = std::min(best_level_[s], dpm_.level(s));
}

const DynamicPolicyMap& Agent::plan() {
  rebuild_dpm_if_needed();
  return dpm_;
}

// The map is kept while it is for the top goal and nothing has marked it for rebuilding (a map
// under construction is kept too, and advanced).
bool Agent::dpm_up_to_date(const Goal& top) const {
  return top.sign == dpm_goal_ && !dpm_dirty_ && dpm_.built() && !dpm_.stale(store_, dpm_signs());
}

const DynamicPolicyMap* Agent::next_dpm(DynamicPolicyMap& aside) const {
  const Goal* top = goals_.top();
  if (top == nullptr) return nullptr;
  const bool up_to_date = dpm_up_to_date(*top);
  if (up_to_date && dpm_.complete()) return &dpm_;
  if (up_to_date || params_.dpm_budget == 0) aside = dpm_;  // continued (or repaired) as decide() would
  bring_up_to_date(aside, top->sign, up_to_date);
  return &aside;
}

namespace {
ValencedArc link(const DynamicPolicyMap& map, const HypothesisStore& store, SignId node) {
  const HypothesisId arc = map.best_arc(node);
  return {map.node_sign(node), arc, map.pv(node), map.level(node), arc == kNone ? kNone : store[arc].r1,
          false, node};
}
}  // namespace

void Agent::active_nodes(const DynamicPolicyMap& map, std::vector<SignId>& out) const {
  out.assign(active_.begin(), active_.end());
  if (!map.regression()) return;
  const std::size_t signs = out.size();
  const Step n = step_ - 1;
  for (SignId s : active_)
    for (SignId v : map.planning_nodes_of(s)) {
      if (!map.reached(v)) continue;
      bool holds = true;
      for (const DynamicPolicyMap::Item& item : map.node_items(v)) {
        if (item.lag == 0) continue;  // its current items are sign s's
        const TraceEntry* past = item.lag <= n ? trace_.at_step(n - item.lag) : nullptr;
        if (past == nullptr || !std::binary_search(past->tokens.begin(), past->tokens.end(), item.base)) {
          holds = false;
          break;
        }
      }
      if (holds) out.push_back(v);
    }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(signs), out.end());
}

ValencedArc Agent::least_cost(const DynamicPolicyMap& map, std::span<const ResponseId> available,
                              HypothesisId also_barred) const {
  const auto allowed = [&](ResponseId r) {
    return available.empty() || r == kNone || std::find(available.begin(), available.end(), r) != available.end();
  };
  // A valenced choice that failed at this perception in this episode is passed over.
  const std::span<const Suspension> here = suspended_here();
  const auto barred = [&](HypothesisId arc) {
    if (arc == also_barred) return true;
    for (const Suspension& s : here)
      if (s.arc == arc) return true;
    return false;
  };
  ValencedArc choice;
  // The nodes ascend and only a strictly lower Pv replaces the choice: ties go to the lower id.
  double best = DynamicPolicyMap::kUnreached;
  const auto consider = [&](SignId s) {
    if (map.best_arc(s) != kNone && map.pv(s) < best && allowed(store_[map.best_arc(s)].r1) &&
        !barred(map.best_arc(s))) {
      best = map.pv(s);
      choice = link(map, store_, s);
    }
  };
  if (!map.regression()) {
    for (SignId s : active_) consider(s);
  } else {
    std::vector<SignId> nodes;
    active_nodes(map, nodes);
    for (SignId s : nodes) consider(s);
  }
  // A course in progress: a pending prediction s1 + r1 ->t s2 made at step m is still an arc
  // towards the goal until it falls due at m + t. Keeping it costs the Ce of the d = m + t − n
  // steps left, d · response_cost(r1) / Cm, plus Pv(s2). It is taken only if strictly cheaper
  // than every active sign's own path, so the active signs' ties and order stay as above. With
  // t = 1 alone no prediction is pending at a response selection, and nothing changes.
  const Step n = step_ - 1;
  for (std::size_t d = 1; d < due_.size(); ++d) {
    for (HypothesisId h : due_[(n + d) % due_.size()]) {
      const Hypothesis& hyp = store_[h];
      if (!map.reached(hyp.s2) || std::isnan(map.built_cost(h))) continue;  // not an arc
      const double rest =
          response_cost_[hyp.r1] * static_cast<double>(d) / hyp.cm + map.pv(hyp.s2);
      if (!(rest < best)) continue;
      if (!allowed(course_response(hyp, static_cast<std::uint32_t>(d)))) continue;
      best = rest;
      choice = {hyp.s1, h, rest, map.level(hyp.s2) + 1,
                course_response(hyp, static_cast<std::uint32_t>(d)), true, hyp.s1};
    }
  }
  return choice;
}

// The response that keeps a course s1 + r1 ->t s2 with d steps left: what the hypotheses of
// the signs active now say makes s2 active in exactly d steps (the least Ce, then the lower
// id). kNone when none says so: the hypothesis names only the first response of its t, and
// its Cm was earned under whatever followed it (mostly exploration), so the animat falls back
// on the default exploratory regime for that step (§2.1), which is also how it learns the
// missing link; repeating r1 would be a guess the hypothesis does not make.
ResponseId Agent::course_response(const Hypothesis& course, std::uint32_t d) const {
  ResponseId response = kNone;
  double best = DynamicPolicyMap::kUnreached;
  HypothesisId best_id = kNone;
  for (SignId s : active_)
    for (const OutArc& out : store_.from(s)) {
      if (out.s2 != course.s2 || out.delay != d) continue;
      const double ce = cost_estimate(store_[out.id], response_cost_);
      if (!std::isfinite(ce)) continue;
      if (ce < best || (ce == best && out.id < best_id)) {
        best = ce;
        best_id = out.id;
        response = out.r1;
      }
    }
  return response;
}

ValencedArc Agent::valenced_choice(std::span<const ResponseId> available) const {
  if (goals_.top() == nullptr) return {};  // no goal, no map (and no map set aside, made per step)
  DynamicPolicyMap aside;
  const DynamicPolicyMap* map = next_dpm(aside);
  bool setback = false;
  return map == nullptr ? ValencedArc{} : choose(*map, available, setback);
}

std::vector<ValencedArc> Agent::valenced_path() const {
  std::vector<ValencedArc> path;
  DynamicPolicyMap aside;
  const DynamicPolicyMap* map = next_dpm(aside);
  if (map == nullptr) return path;
  // Each link's sign is settled, so a path of distinct signs has at most settled().size()
  // links; a longer one repeats a sign (only a corrupted map could) and is cut there.
  for (ValencedArc at = least_cost(*map);
       at.arc != kNone && path.size() < map->settled().size();) {
    path.push_back(at);
    at = link(*map, store_, at.course ? store_[at.arc].s2 : map->next(at.node));
    if (at.arc == kNone) path.push_back(at);
  }
  return path;
}

std::vector<std::pair<Step, HypothesisId>> Agent::pending() const {
  std::vector<std::pair<Step, HypothesisId>> out;
  pending_predictions().each([&out](const auto& p) { out.push_back(p); });
  return out;
}

std::uint64_t Agent::state_hash() const {
  // Every field of the saved state, through its one field list (agent.hpp): what a checkpoint
  // holds is exactly what the hash covers, the stale-within-epsilon DPM included.
  return hash_fields(*this);
}

}  // namespace srse
