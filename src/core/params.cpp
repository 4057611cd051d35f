#include "core/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace srse {

Params::Params() {
  for_each_param([this](const auto& p) { this->*p.member = p.fallback; });
}

std::string param_number(double x) {
  if (x == std::floor(x) && std::fabs(x) < 1e18) return std::to_string(static_cast<long long>(x));
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
  return std::string(buf, end);
}

std::vector<std::string> param_choices(const char* choices) {
  std::vector<std::string> names(1);
  for (const char* c = choices; *c != '\0'; ++c) {
    if (*c == '|') names.emplace_back();
    else names.back() += *c;
  }
  return names;
}

std::string param_choice_list(const char* choices) {
  const auto names = param_choices(choices);
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return text;
}

bool ParamRange::contains(double x) const {
  switch (kind) {
    case Kind::kNone: return true;
    case Kind::kFinite: return std::isfinite(x);
    case Kind::kAtLeast: return std::isfinite(x) && x >= low;
    case Kind::kInterval: return std::isfinite(x) && (above ? x > low : x >= low) && x <= high;
  }
  return false;
}

std::string ParamRange::requirement(bool integer) const {
  switch (kind) {
    case Kind::kNone: return {};
    case Kind::kFinite: return "must be finite";
    case Kind::kAtLeast: return (integer ? "must be at least " : "must be >= ") + param_number(low);
    case Kind::kInterval:
      if (integer) return "must be in " + param_number(low) + ".." + param_number(high);
      return std::string("must be in ") + (above ? "(" : "[") + param_number(low) + ", " +
             param_number(high) + "]";
  }
  return {};
}

std::string Params::change_problem(const Params& next) const {
  const auto fixed = [](const char* option) { return std::string(option) + ": cannot change during a run"; };
  if (next.trace_length != trace_length) return fixed("trace-length");
  if (next.differentiation != differentiation) return fixed("differentiation");
  if (next.max_hypotheses != max_hypotheses) return fixed("max-hypotheses");
  if (next.dpm_budget != dpm_budget) return fixed("dpm-budget");
  if (next.chance_rate != chance_rate) return fixed("chance-rate");
  return {};
}

std::string ParamRange::text() const {
  switch (kind) {
    case Kind::kNone: return {};
    case Kind::kFinite: return "any finite number";
    case Kind::kAtLeast: return "at least " + param_number(low);
    case Kind::kInterval:
      return (above ? "above " : "") + param_number(low) + " to " + param_number(high);
  }
  return {};
}

std::string check_creation_delays(const Params& p) {
  const auto& delays = p.creation_delays;
  if (delays.empty()) return "at least one delay is needed";
  for (std::size_t i = 0; i < delays.size(); ++i) {
    const auto t = delays[i];
    if (t < 1 || t > p.trace_length) return "each delay must be in 1..trace-length";
    for (std::size_t j = 0; j < i; ++j)
      if (delays[j] == t) return "a delay is given twice";
  }
  return {};
}

// The trace must still hold the step before an activation when its prediction falls due.
std::string check_differentiation_depth(const Params& p) {
  if (p.differentiation_depth < 1) return "must be at least 1";
  std::uint32_t longest = 0;
  for (auto t : p.creation_delays) longest = std::max(longest, t);
  if (p.differentiation && p.differentiation_depth + longest > p.trace_length)
    return std::to_string(p.differentiation_depth) + " steps before a creation delay of " +
           std::to_string(longest) + " need trace-length " +
           std::to_string(p.differentiation_depth + longest) + " or more (give --trace-length, a smaller " +
           "--differentiation-depth, or --differentiation off)";
  return {};
}

std::string Params::validate() const {
  std::string why;
  for_each_param([&](const auto& p) {
    if (!why.empty()) return;
    using T = std::remove_cvref_t<decltype(this->*p.member)>;
    if (p.check != nullptr) {
      if (std::string bad = p.check(*this); !bad.empty()) why = p.option_name() + ": " + bad;
    } else if constexpr (std::is_enum_v<T>) {
      if (static_cast<std::size_t>(this->*p.member) >= param_choices(p.choices).size())
        why = p.option_name() + ": must be " + param_choice_list(p.choices);
    } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (!p.range.contains(static_cast<double>(this->*p.member)))
        why = p.option_name() + ": " + p.range.requirement(std::is_integral_v<T>);
    }
  });
  return why;
}

}  // namespace srse
