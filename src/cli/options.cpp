#include <algorithm>
#include <iostream>
#include <string>
#include <type_traits>

#include "cli/command.hpp"

namespace po = boost::program_options;

namespace srse::cli {

po::options_description command_options(const char* title) {
  po::options_description o(title);
  o.add_options()("help,h", "show this help");
  return o;
}

namespace {
// One row of the parameter table (core/params.hpp) as its option.
template <class T>
void add_model_option(po::options_description& o, Params& p, const Param<T>& row) {
  const std::string name = row.option_name();
  T& field = p.*row.member;
  if constexpr (std::is_same_v<T, bool>) {
    if (row.kind == OptionKind::kFlag) {
      o.add_options()(name.c_str(), po::bool_switch(&field), row.help);
    } else if (row.kind == OptionKind::kOnOff) {
      o.add_options()(name.c_str(),
                      po::value<std::string>()
                          ->default_value(param_default_text(row))
                          ->notifier([&field, name](const std::string& v) {
                            if (v != "on" && v != "off")
                              throw UsageError("--" + name + ": expected on or off, got '" + v + "'");
                            field = v == "on";
                          }),
                      row.help);
    }
  } else if constexpr (std::is_enum_v<T>) {
    const std::vector<std::string> names = param_choices(row.choices);
    const std::string expected = param_choice_list(row.choices);
    o.add_options()(name.c_str(),
                    po::value<std::string>()
                        ->default_value(param_default_text(row))
                        ->notifier([&field, name, names, expected](const std::string& v) {
                          const auto at = std::find(names.begin(), names.end(), v);
                          if (at == names.end())
                            throw UsageError("--" + name + ": expected " + expected + ", got '" + v + "'");
                          field = static_cast<T>(at - names.begin());
                        }),
                    row.help);
  } else if (row.kind == OptionKind::kEnables) {
    bool& enabled = p.*row.enables;
    o.add_options()(name.c_str(), po::value(&field)->notifier([&enabled](const T&) { enabled = true; }),
                    row.help);
  } else if constexpr (IsVector<T>::value) {
    o.add_options()(name.c_str(), po::value(&field)->multitoken()->default_value(row.fallback, param_default_text(row)),
                    row.help);
  } else {
    o.add_options()(name.c_str(), po::value(&field)->default_value(row.fallback, param_default_text(row)),
                    row.help);
  }
}
}  // namespace

po::options_description model_options(Params& p) {
  po::options_description o("Model options (srse-model(7))");
  for_each_param([&](const auto& row) {
    if (row.kind != OptionKind::kNone) add_model_option(o, p, row);
  });
  return o;
}

po::options_description run_options(RunConfig& run, std::vector<std::string>& params,
                                    const char* title) {
  po::options_description o(title);
  o.add_options()
    ("plugin", po::value(&run.plugin), "world plugin name or path (default: from the world file)")
    ("trials", po::value(&run.trials)->default_value(run.trials), "number of trials")
    ("goal", po::value(&run.goal), "assert this goal at the start of each rewarded trial: "
                                   "'end' (the end location) or a sign 'tok&tok'")
    ("goal-from-trial", po::value(&run.goal_from_trial)->default_value(run.goal_from_trial),
     "first trial in which the goal is asserted (earlier trials are unrewarded)")
    ("seed", po::value(&run.seed)->default_value(run.seed), "seed of the animat and the world")
    ("max-steps", po::value(&run.max_steps)->default_value(run.max_steps), "cap on steps per trial")
    ("param", po::value(&params)->composing(), "world parameter key=value (repeatable)");
  return o;
}

void check_run_options(RunConfig& run, const std::vector<std::string>& params,
                       const std::vector<std::string>& args) {
  require_range("trials", run.trials, 1, kMaxTrials);
  require_range("max-steps", run.max_steps, 1, kMaxStepsPerTrial);
  if (option_given(args, "goal-from-trial")) {  // else it is its default, 1
    if (run.goal.empty()) throw UsageError("--goal-from-trial: needs --goal (without a goal no trial is rewarded)");
    if (run.goal_from_trial < 1 || run.goal_from_trial > run.trials)
      throw UsageError("--goal-from-trial: must be in 1.." + std::to_string(run.trials) + " (--trials), got " +
                       std::to_string(run.goal_from_trial));
  }
  require_nonempty(args, "goal", run.goal);
  require_nonempty(args, "plugin", run.plugin);
  run.world_params = world_params(params);
}

std::vector<std::pair<std::string, std::string>> world_params(const std::vector<std::string>& params) {
  std::vector<std::pair<std::string, std::string>> kv;
  for (const auto& p : params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--param: expected key=value, got '" + p + "'");
    kv.emplace_back(p.substr(0, eq), p.substr(eq + 1));
  }
  return kv;
}

bool parse_with_file(const std::string& command, const std::string& usage,
                     const po::options_description& visible, std::string& file,
                     const std::vector<std::string>& args, po::variables_map* given) {
  po::options_description hidden;
  hidden.add_options()("file", po::value(&file));
  po::positional_options_description pos;
  pos.add("file", 1);
  return parse_options(command, usage + " [options]", visible, pos, hidden, args, given);
}

void check_model_options(const Params& p) {
  if (auto why = p.validate(); !why.empty()) throw UsageError("--" + why);
}

namespace {
// Boost.Program_options reads "-1" into an unsigned option as 2^64 - 1; refuse any negative
// number given to one, naming the option.
void reject_negative_unsigned(const po::options_description& desc, const po::parsed_options& parsed) {
  for (const auto& opt : parsed.options) {
    if (opt.string_key.empty() || opt.value.empty()) continue;
    const auto* d = desc.find_nothrow(opt.string_key, false);
    if (d == nullptr) continue;
    const auto* typed = dynamic_cast<const po::typed_value_base*>(d->semantic().get());
    if (typed == nullptr) continue;
    const auto& type = typed->value_type();
    const bool is_unsigned = type == typeid(unsigned) || type == typeid(unsigned long) ||
                             type == typeid(unsigned long long) ||
                             type == typeid(std::vector<std::uint32_t>);
    if (!is_unsigned) continue;
    for (const auto& v : opt.value)
      if (v.find('-') != std::string::npos)
        throw UsageError("--" + opt.string_key + ": must not be negative, got '" + v + "'");
  }
}
}  // namespace

bool option_given(const std::vector<std::string>& args, const std::string& name) {
  const std::string flag = "--" + name;
  for (const auto& a : args)
    if (a == flag || a.rfind(flag + "=", 0) == 0) return true;
  return false;
}

void require_nonempty(const std::vector<std::string>& args, const std::string& name,
                      const std::string& value) {
  if (value.empty() && option_given(args, name)) throw UsageError("--" + name + ": must not be empty");
}

void require_range(const std::string& name, std::uint64_t value, std::uint64_t low,
                   std::uint64_t high) {
  if (value < low || value > high)
    throw UsageError("--" + name + ": must be in " + std::to_string(low) + ".." +
                     std::to_string(high) + ", got " + std::to_string(value));
}

bool parse_options(const std::string& command, const std::string& usage,
                   const po::options_description& visible,
                   const po::positional_options_description& positional,
                   const po::options_description& hidden, const std::vector<std::string>& args,
                   po::variables_map* given) {
  po::options_description all;
  all.add(visible).add(hidden);
  po::variables_map vm;
  try {
    // Boost's default style guesses an abbreviated long option (--trial for --trials): off, so
    // that every option means exactly what it names, on the command line and in sweep specs
    // (whose options reach srse experiment through here), and option_given() agrees with it.
    const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
    const auto parsed =
        po::command_line_parser(args).options(all).positional(positional).style(style).run();
    reject_negative_unsigned(all, parsed);
    po::store(parsed, vm);
    if (vm.count("help")) {
      std::cout << "Usage: srse " << command << " " << usage << "\n\n" << visible
                << "\nSee srse-" << command << "(1).\n";
      return false;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  if (given != nullptr) *given = std::move(vm);
  return true;
}

}  // namespace srse::cli
