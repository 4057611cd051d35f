// core/params.hpp — every parameter of the Dynamic Expectancy Model, in one table.
//
// Each parameter is one row of for_each_param() below: its name, its member, its default, its
// range, its help, the Params class version it came in. The rows give Params its defaults
// (Params()), its checks (Params::validate) and its field list; src/cli/options.cpp makes the
// command line's options from them, and srse-model(7)'s PARAMETERS section is generated from
// them (src/cli/params_manual.hpp; tests/test_params.cpp compares all of these). A new
// parameter is a member and a row. Defaults are the paper's (α 0.5, β 0.2, λ 0.25, §3.2) or,
// where the paper is silent, the choices documented in srse-model(7).
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "core/fields.hpp"

namespace srse {

/// The largest --dpm-budget (a negative value given on a command line wraps past it).
inline constexpr std::uint64_t kMaxDpmBudget = 1'000'000'000'000;
/// The largest --max-hypotheses (hypothesis ids are 32-bit, kNone excluded).
inline constexpr std::uint64_t kMaxHypothesisCap = 4'000'000'000;

/// What a hypothesis's success rate is judged against (srse-model(7), HYPOTHESIS MANAGEMENT,
/// Statistics): how often its s2 appears when it does not predict it, over every perception
/// (kUnconditional), or over the perceptions t steps after its r1 was taken (kResponse).
enum class ChanceRate : std::uint8_t { kUnconditional, kResponse };

struct Params {
  /// Every field at its row's default.
  Params();

  double alpha;                 ///< reinforcement rate α of eqn 2a
  double beta;                  ///< extinction rate β of eqn 2b
  double lambda;                ///< learning probability rate λ
  double cm_initial;            ///< Cm of a newly created μ-hypothesis
  std::uint32_t trace_length;   ///< steps kept in the token, sign and response traces
  std::vector<std::uint32_t> creation_delays;  ///< the delays t tried at each creation opportunity
  double dpm_rebuild_epsilon;   ///< an arc's Ce change that rebuilds the DPM
  std::uint64_t dpm_budget;     ///< arcs examined per cycle by the anytime DPM (0: unlimited)
  bool vlpb;                    ///< valence level pre-bias (paper §4)
  double vlpb_gain;             ///< weight of the pre-bias: λ' = λ + (1-λ)·gain/(1+level)
  bool reward_boost;            ///< use reward_alpha for corroborations that reach a rewarded goal
  double reward_alpha;          ///< the boosted α (paper §4 alternative)
  double goal_priority;         ///< the priority of goals asserted by the trial protocol
  // --- hypothesis management (paper §2.3; srse-model(7), HYPOTHESIS MANAGEMENT) ---------------
  bool differentiation;         ///< judge: discard at chance, differentiate partial hypotheses
  std::uint32_t min_evidence;   ///< predictions made before a hypothesis is judged
  double reliable_rate;         ///< a judged success rate from which a hypothesis is reliable
  double chance_margin;         ///< a rate at most chance plus this is at chance
  std::uint32_t differentiation_depth;  ///< steps back a temporal token looks (1..)
  std::uint32_t max_sign_items; ///< the most tokens of a sign made by differentiation
  std::uint64_t max_hypotheses; ///< the most live hypotheses (0: no cap)
  ChanceRate chance_rate;       ///< the circumstances a hypothesis's chance rate is counted in
  /// Fall back on the default behaviour where a valenced choice failed (srse-model(7),
  /// RESPONSE SELECTION, "Failed valenced choices").
  bool fallback;

  /// Whether the per-sign activity counts behind the chance rate are kept.
  bool keeps_statistics() const { return differentiation || max_hypotheses > 0; }
  /// Whether the per-response counts behind the response-conditioned chance rate are kept.
  bool keeps_response_statistics() const {
    return keeps_statistics() && chance_rate == ChanceRate::kResponse;
  }
  /// The response-conditioned management: its chance rate, studies that begin at a success and
  /// see two, and pairs of features (the unconditional rate keeps the management before them).
  bool conditioned() const { return chance_rate == ChanceRate::kResponse; }

  /// Empty when every field is in range; otherwise "<option>: <why>" for the first bad field.
  std::string validate() const;
  /// Empty when an agent with these parameters may go on with `next` (a protocol's phase,
  /// srse-protocol(5)); otherwise "<option>: cannot change during a run" for the first field
  /// that lays out the agent's state: the trace length, whether statistics are kept
  /// (differentiation, max-hypotheses) and which (chance-rate: the response statistics, and a
  /// DPM through conjunctive signs), or whether the map is built over several cycles (dpm-budget).
  std::string change_problem(const Params& next) const;

  friend bool operator==(const Params&, const Params&) = default;
};

/// The range of a number: [low, high] (open at low when `above`), or from low up, or any
/// finite number. Integers are written low..high.
struct ParamRange {
  enum class Kind : std::uint8_t { kNone, kInterval, kAtLeast, kFinite };
  Kind kind = Kind::kNone;
  double low = 0, high = 0;
  bool above = false;  ///< low itself is out of range
  bool contains(double x) const;
  /// "must be in [0, 1]", "must be in 1..64", "must be >= 0", "must be at least 1", ...
  std::string requirement(bool integer) const;
  /// As srse-model(7) says it: "0 to 1", "above 0 to 1", "at least 0", "any finite number".
  std::string text() const;
};

/// How a parameter is given on the command line.
enum class OptionKind : std::uint8_t {
  kValue,    ///< --name VALUE, with its default shown
  kFlag,     ///< --name turns it on (a bool, default off)
  kOnOff,    ///< --name on|off (a bool)
  kEnables,  ///< --name VALUE, which also turns the bool `enables` on (no default shown)
  kChoice,   ///< --name A|B|...: an enum, its values named by `choices` in order
  kNone,     ///< no option of its own
};

/// One row of the table.
template <class T>
struct Param {
  const char* name;      ///< the field's name in the saved state and in srse-model(7)
  T Params::*member;
  T fallback;            ///< the default
  const char* help;      ///< --help's line
  const char* option = nullptr;  ///< the command-line option when not the name with '-' for '_'
  OptionKind kind = OptionKind::kValue;
  bool Params::*enables = nullptr;  ///< kEnables: the bool the option turns on
  ParamRange range;
  /// A check that needs other fields (creation delays against the trace), and how srse-model(7)
  /// states the range then: "" when the value is fine, else the requirement.
  std::string (*check)(const Params&) = nullptr;
  const char* range_text = "";
  const char* doc = "";  ///< srse-model(7)'s description, in roff (help when empty)
  /// kChoice: the names of the enum's values, in the order of their numbers, '|' between them.
  const char* choices = "";
  std::uint32_t since = 1;  ///< the Params class version it came in
  T before;              ///< what a state of before `since` holds (the default unless given)

  Param(const char* n, T Params::*m, T def, const char* h)
      : name(n), member(m), fallback(def), help(h), before(def) {}
  Param& in(double low, double high, bool above = false) {
    range = {ParamRange::Kind::kInterval, low, high, above};
    return *this;
  }
  Param& at_least(double low) {
    range = {ParamRange::Kind::kAtLeast, low, 0, false};
    return *this;
  }
  Param& finite() {
    range = {ParamRange::Kind::kFinite, 0, 0, false};
    return *this;
  }
  Param& checked_by(std::string (*f)(const Params&), const char* text) {
    check = f;
    range_text = text;
    return *this;
  }
  Param& given_as(const char* o, OptionKind k = OptionKind::kValue) {
    option = o;
    kind = k;
    return *this;
  }
  Param& as(OptionKind k) {
    kind = k;
    return *this;
  }
  Param& enabling(bool Params::*flag) {
    kind = OptionKind::kEnables;
    enables = flag;
    return *this;
  }
  Param& choosing(const char* names) {
    kind = OptionKind::kChoice;
    choices = names;
    return *this;
  }
  Param& documented(const char* d) {
    doc = d;
    return *this;
  }
  Param& since_version(std::uint32_t v) {
    since = v;
    return *this;
  }
  Param& since_version(std::uint32_t v, T older) {
    since = v;
    before = older;
    return *this;
  }
  /// The option's name ("" for none): `option`, or the name with '-' for '_'.
  std::string option_name() const {
    if (kind == OptionKind::kNone) return {};
    std::string o = option != nullptr ? option : name;
    for (char& c : o)
      if (c == '_') c = '-';
    return o;
  }
};

/// The names of a kChoice row's values ("unconditional|response": {"unconditional", "response"}).
std::vector<std::string> param_choices(const char* choices);
/// The names as a message gives them: "unconditional or response", "a, b or c".
std::string param_choice_list(const char* choices);

/// A number as the table's texts give it: an integer without a point, else the shortest form
/// that reads back as the same double ("0.2", not 0.20000000000000001).
std::string param_number(double x);
/// A row's default as --help and srse-model(7) give it: "0.5", "8", "1 2", "on".
template <class T>
std::string param_default_text(const Param<T>& p) {
  if constexpr (std::is_same_v<T, bool>) {
    return p.fallback ? "on" : "off";
  } else if constexpr (std::is_enum_v<T>) {
    const auto names = param_choices(p.choices);
    const auto at = static_cast<std::size_t>(p.fallback);
    return at < names.size() ? names[at] : std::string();
  } else if constexpr (std::is_same_v<T, std::vector<std::uint32_t>>) {
    std::string text;
    for (auto t : p.fallback) text += (text.empty() ? "" : " ") + std::to_string(t);
    return text;
  } else {
    return param_number(static_cast<double>(p.fallback));
  }
}

std::string check_creation_delays(const Params& p);
std::string check_differentiation_depth(const Params& p);

/// The table: calls f(row) for each parameter, in the order of --help and srse-model(7).
template <class F>
void for_each_param(F&& f) {
  using P = Params;
  using D = Param<double>;
  using U = Param<std::uint32_t>;
  using L = Param<std::uint64_t>;
  using B = Param<bool>;
  using C = Param<ChanceRate>;
  f(D("alpha", &P::alpha, 0.5, "reinforcement rate α (eqn 2a)").in(0, 1)
        .documented("Reinforcement rate \\(*a of eqn 2a."));
  f(D("beta", &P::beta, 0.2, "extinction rate β (eqn 2b)").in(0, 1)
        .documented("Extinction rate \\(*b of eqn 2b."));
  f(D("lambda", &P::lambda, 0.25, "learning probability rate λ").in(0, 1)
        .documented("Learning probability rate \\(*l: the probability that an opportunity to\n"
                    "create a hypothesis is taken."));
  f(D("cm_initial", &P::cm_initial, 0.5, "Cm of a new hypothesis").in(0, 1, true)
        .documented(".I Cm\nof a newly created hypothesis."));
  f(U("trace_length", &P::trace_length, 8, "steps kept in the traces").in(1, 64)
        .documented("Steps kept in the token, sign and response traces; also the longest delay\n"
                    ".IR t ."));
  f(Param<std::vector<std::uint32_t>>("creation_delays", &P::creation_delays, {1},
                                      "delays t tried when creating a hypothesis")
        .checked_by(check_creation_delays, "each 1 to trace_length")
        .documented("The delays\n.I t\ntried at each creation opportunity, in order; at least one."));
  f(D("dpm_rebuild_epsilon", &P::dpm_rebuild_epsilon, 0.0,
      "rebuild the DPM when an arc's Ce changed by more than this")
        .given_as("dpm-epsilon").at_least(0)
        .documented("The DPM is rebuilt when an arc's Ce has changed by more than this since the\n"
                    "build (0: any change rebuilds)."));
  f(L("dpm_budget", &P::dpm_budget, 0, "arcs the DPM examines per cycle while under construction (0: unlimited)")
        .in(0, static_cast<double>(kMaxDpmBudget)).since_version(2)
        .documented("Arcs the DPM examines per sense\\(enact cycle while under construction\n"
                    "(0: unlimited); see\n.BR \"The anytime DPM\" ."));
  f(B("vlpb", &P::vlpb, false, "enable valence level pre-bias (paper §4)").as(OptionKind::kFlag)
        .documented("Valence level pre-bias (\\(sc4)."));
  f(D("vlpb_gain", &P::vlpb_gain, 0.5, "VLPB gain").in(0, 1)
        .documented("The gain of the pre-bias in \\(*l'."));
  f(B("reward_boost", &P::reward_boost, false, "").as(OptionKind::kNone)
        .documented("Use\n.B reward_alpha\nfor successful predictions of a rewarded goal."));
  f(D("reward_alpha", &P::reward_alpha, 0.9, "enable reward-boosted α with this value at a rewarded goal")
        .in(0, 1).enabling(&P::reward_boost)
        .documented("The boosted \\(*a.\nOn the command line giving the option both sets it and turns\n"
                    ".B reward_boost\non, so the default 0.9 is not reachable from\n.BR srse\\-run (1)."));
  f(D("goal_priority", &P::goal_priority, 1.0, "priority of the goal the trial protocol asserts").finite()
        .documented("The priority of the goal the trial protocol asserts."));
  f(B("differentiation", &P::differentiation, true,
      "judge hypotheses: discard those at chance, differentiate partial ones (on|off)")
        .as(OptionKind::kOnOff).since_version(3, false)
        .documented("Judge hypotheses, discard those at chance and differentiate partial ones\n(see\n"
                    ".BR \"HYPOTHESIS MANAGEMENT\" ).\nA state saved before management holds off."));
  f(U("min_evidence", &P::min_evidence, 20, "predictions a hypothesis makes before it is judged")
        .in(1, 1'000'000).since_version(3)
        .documented("Activations before a hypothesis is judged; also the length of a study."));
  f(D("reliable_rate", &P::reliable_rate, 0.9, "success rate from which a judged hypothesis is reliable")
        .in(0, 1, true).since_version(3)
        .documented("A judged hypothesis with at least this success rate is reliable."));
  f(D("chance_margin", &P::chance_margin, 0.0, "a success rate at most chance plus this is at chance")
        .in(0, 1).since_version(3)
        .documented("A judged hypothesis whose success rate is at most its chance rate plus this\n"
                    "is at chance."));
  f(U("differentiation_depth", &P::differentiation_depth, 2, "steps back a temporal token may look")
        .checked_by(check_differentiation_depth, "1 to trace_length minus the longest creation delay")
        .since_version(3)
        .documented("How many steps back a temporal feature may look (the upper bound is checked\n"
                    "while differentiation is on)."));
  f(U("max_sign_items", &P::max_sign_items, 4, "the most tokens in a sign made by differentiation")
        .in(1, 64).since_version(3)
        .documented("The most tokens a sign may have for a study to add one more (1: judge and\n"
                    "discard only)."));
  f(L("max_hypotheses", &P::max_hypotheses, 0,
      "the most live hypotheses, evicting the lowest-ranked past it (0: no cap)")
        .in(0, static_cast<double>(kMaxHypothesisCap)).since_version(3)
        .documented("The most live hypotheses; past it the lowest-ranked are evicted (0: no cap)."));
  // Both default to the model before them, so that a run, its state and its hash are as they were.
  f(C("chance_rate", &P::chance_rate, ChanceRate::kUnconditional,
      "what a hypothesis is judged against: how often its s2 follows its r1 without it "
      "(response) or appears at all without it (unconditional)")
        .choosing("unconditional|response").since_version(4)
        .documented("What a hypothesis is judged against\n"
                    ".RB ( Statistics ,\nunder\n.BR \"HYPOTHESIS MANAGEMENT\" ):\n"
                    "how often its\n.I s2\nfollows its\n.I r1\n"
                    "without it (response), or appears at all without it (unconditional, the\n"
                    "rule of earlier versions; it also keeps their studies of single features\n"
                    "and their DPM of one-token arcs, so that their results reproduce)."));
  f(B("fallback", &P::fallback, false,
      "use the default behaviour where a valenced choice failed in this episode (on|off)")
        .as(OptionKind::kOnOff).since_version(4)
        .documented("Fall back on the default behaviour where a valenced choice failed in this\n"
                    "goal episode\n.RB ( \"Failed valenced choices\" ,\nunder\n"
                    ".BR \"RESPONSE SELECTION\" )."));
}

/// The field list: a row each, in saved order (a later version's rows after the earlier's).
SRSE_FIELDS(Params, "parameter") {
  for_each_param([&](const auto& p) { v(p.name, s.*p.member, p.since, p.before); });
}

}  // namespace srse
