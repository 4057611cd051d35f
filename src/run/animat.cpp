#include "run/animat.hpp"

#include <stdexcept>

#include "run/plugin_loader.hpp"
#include "run/world_calls.hpp"
#include "srse/rng.hpp"

namespace srse {

const WorldParams& PhasedWorlds::world_params(std::uint64_t trial) const {
  const Phase* p = phase_of(phases, trial);
  if (p == nullptr) throw std::invalid_argument("trial " + std::to_string(trial) + " is in no phase");
  return p->world_params;
}

std::shared_ptr<World> PhasedWorlds::make(std::uint64_t trial) const {
  return source->create(seed, world_params(trial));
}

std::shared_ptr<World> PhasedWorlds::world_for(const std::shared_ptr<World>& current, std::uint64_t current_trial,
                                               std::uint64_t trial) const {
  if (world_params(trial) == world_params(current_trial)) return current;
  auto next = make(trial);
  if (const std::string why = world_change_problem(current->info(), next->info()); !why.empty())
    throw std::invalid_argument("trial " + std::to_string(trial) +
                                ": the world of its phase cannot replace the one before: " + why);
  return next;
}

std::string world_change_problem(const WorldInfo& current, const WorldInfo& next) {
  if (next.name != current.name) return "the world is " + next.name + "'s, not " + current.name + "'s";
  if (next.tokens != current.tokens) return "its tokens differ (a phase may not change what the robot can perceive)";
  if (next.end_token != current.end_token) return "its end token differs";
  if (next.responses.size() != current.responses.size()) return "its responses differ";
  for (std::size_t r = 0; r < next.responses.size(); ++r)
    if (next.responses[r].name != current.responses[r].name || next.responses[r].cost != current.responses[r].cost)
      return "its responses differ (response " + current.responses[r].name + ")";
  return {};
}


std::vector<double> response_costs(const WorldInfo& info) {
  std::vector<double> costs;
  for (const auto& r : info.responses) costs.push_back(r.cost);
  return costs;
}

std::string TrialResult::mode_summary() const {
  std::string only;
  int used = 0;
  for (std::size_t m = 0; m < kModeCount; ++m) {
    if (steps_by_mode[m] == 0) continue;
    ++used;
    only = mode_name(static_cast<Mode>(m));
  }
  if (used == 0) return "none";
  return used == 1 ? only : "mixed";
}

Animat::Animat(std::shared_ptr<const WorldSource> source, WorldParams world_params, Params params,
               std::uint64_t seed)
    : source_(std::move(source)),
      world_params_(std::move(world_params)),
      world_(source_->create(seed, world_params_)),
      agent_(std::move(params), response_costs(world_->info()), seed),
      seed_(seed) {
  intern_world_tokens();
}

Animat::Animat(std::shared_ptr<const PhasedWorlds> phases, Params params)
    : source_(phases->source),
      phases_(std::move(phases)),
      world_(phases_->make(1)),
      agent_(std::move(params), response_costs(world_->info()), phases_->seed),
      seed_(phases_->seed) {
  intern_world_tokens();
}

WorldCalls Animat::calls() const { return WorldCalls(*world_); }

void Animat::intern_world_tokens() {
  // Every world token is interned up front, in the world's order, so the step loop maps tokens
  // by index and never touches strings. Interning is not seeing: novelty is still first sight.
  const auto& names = world_->info().tokens;
  agent_token_of_.reserve(names.size());
  for (std::uint32_t w = 0; w < names.size(); ++w) {
    const TokenId t = agent_.intern_token(names[w]);
    agent_token_of_.push_back(t);
    if (world_token_of_.size() <= t) world_token_of_.resize(t + 1, kNone);
    world_token_of_[t] = w;
  }
}

SignId Animat::goal_sign(const std::string& text) {
  if (text == "end") {
    const TokenId t = agent_token_of_.at(world_->info().end_token);
    const SignId s = agent_.signs().token_sign(t);
    return s != kNone ? s : agent_.make_sign({t});
  }
  std::vector<TokenId> items;
  for (const std::string& part : split_sign_text(text)) {
    const TokenId t = agent_.signs().find_token(part);
    if (part.empty() || t == kNone || world_token(t) == kNone)
      throw std::invalid_argument("'" + part + "' is not a token of this world");
    items.push_back(t);
  }
  return agent_.make_sign(std::move(items));
}

void Animat::observe_and_perceive() {
  calls().observe(world_tokens_, agent_.step());
  tokens_.clear();
  for (std::uint32_t w : world_tokens_) tokens_.push_back(agent_token_of_[w]);
  agent_.perceive(tokens_);
}

std::shared_ptr<World> Animat::world_for(std::uint64_t trial) const {
  return phases_ ? phases_->world_for(world_, world_trial_, trial) : world_;
}

void Animat::enter_phase(std::uint64_t trial) {
  if (!phases_) return;
  const Phase* phase = phase_of(phases_->phases, trial);
  if (phase == nullptr) throw std::invalid_argument("trial " + std::to_string(trial) + " is in no phase");
  auto world = world_for(trial);
  if (phase->params != agent_.params()) agent_.set_params(phase->params);
  world_ = std::move(world);
  world_trial_ = trial;
}

void Animat::begin_trial(const TrialSpec& spec) {
  if (in_trial_) end_trial();
  enter_phase(trials_done_ + 1);
  spec_ = spec;
  current_ = TrialResult{};
  current_.trial = trials_done_ + 1;
  current_.management_base = {agent_.differentiated_count(), agent_.discarded_count(),
                              agent_.evicted_count()};
  in_trial_ = true;
  calls().reset(mix_seed(seed_, current_.trial), agent_.step());
  agent_.start_trial();
  protocol_goal_ = kNone;
  if (spec.rewarded) {
    protocol_goal_ = goal_sign(spec.goal);
    agent_.assert_goal(protocol_goal_, agent_.params().goal_priority, /*rewarded=*/true);
  }
  observe_and_perceive();
}

bool Animat::trial_over() const {
  return calls().done(agent_.step()) || current_.steps >= spec_.max_steps;
}

Decision Animat::step(std::optional<ResponseId> operator_command) {
  // The mask is asked for at every step, whoever then chooses: it is a function of the world's
  // state, so it is not saved, and the same checks apply to every step of a run.
  WorldCalls calls(*world_);
  calls.legal_responses(available_, agent_.step());
  const Decision d = agent_.decide(operator_command, available_);
  calls.act(d.response, agent_.step());
  ++current_.steps;
  ++current_.steps_by_mode[static_cast<std::size_t>(d.mode)];
  observe_and_perceive();
  return d;
}

TrialResult Animat::end_trial() {
  if (protocol_goal_ != kNone) agent_.remove_goal(protocol_goal_);
  protocol_goal_ = kNone;
  in_trial_ = false;
  ++trials_done_;
  current_.reached_end = calls().done(agent_.step());
  current_.hypotheses = agent_.hypotheses().size();
  current_.signs = agent_.signs().size();
  if (agent_.params().keeps_statistics()) {
    const Census c = agent_.census();
    current_.reliable = c[HypothesisClass::kReliable];
    current_.partial = c[HypothesisClass::kPartial];
    current_.at_chance = c[HypothesisClass::kAtChance];
  }
  current_.differentiated = agent_.differentiated_count() - current_.management_base[0];
  current_.discarded = agent_.discarded_count() - current_.management_base[1];
  current_.evicted = agent_.evicted_count() - current_.management_base[2];
  return current_;
}

TrialResult Animat::run_trial(const TrialSpec& spec,
                              const std::function<void(const Animat&, const Decision&)>& on_step) {
  begin_trial(spec);
  while (!trial_over()) {
    const Decision d = step();
    if (on_step) on_step(*this, d);
  }
  return end_trial();
}

AnimatView Animat::snapshot() const {
  return AnimatView{agent_, calls().save(agent_.step()), seed_, trials_done_, in_trial_, spec_, protocol_goal_, current_};
}

AnimatState Animat::copy_state() const {
  return AnimatState{agent_, calls().save(agent_.step()), seed_, trials_done_, in_trial_, spec_, protocol_goal_, current_};
}

void Animat::restore(const AnimatState& s) {
  Agent agent = s.agent;  // checked when it was loaded (core/agent_restore.cpp)
  if (agent.response_count() != world_->info().responses.size())
    throw std::invalid_argument("the saved agent has " + std::to_string(agent.response_count()) +
                                " responses, the world " +
                                std::to_string(world_->info().responses.size()));
  // The saved agent must know the world's tokens under the same ids this animat maps them to.
  for (std::uint32_t w = 0; w < agent_token_of_.size(); ++w) {
    const TokenId t = agent_token_of_[w];
    if (t >= agent.signs().token_count() ||
        agent.signs().token_name(t) != world_->info().tokens[w])
      throw std::invalid_argument("the saved agent's tokens are not this world's");
  }
  if (s.protocol_goal != kNone && s.protocol_goal >= agent.signs().size())
    throw std::invalid_argument("protocol goal out of range");
  const std::uint64_t trial = world_trial(s);
  std::shared_ptr<World> world = world_for(trial);
  WorldCalls(*world).load(s.world, agent.step());  // throws, unchanged, on bad bytes: the last step that can fail
  world_ = std::move(world);
  world_trial_ = trial;
  agent_ = std::move(agent);
  seed_ = s.seed;
  trials_done_ = s.trials_done;
  in_trial_ = s.in_trial;
  spec_ = s.spec;
  protocol_goal_ = s.protocol_goal;
  current_ = s.current;
}

std::uint64_t Animat::state_hash() const { return hash_fields(snapshot()); }

}  // namespace srse
