#include "run/protocol.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>

#include "run/sweep.hpp"

namespace srse {

namespace {

template <class T>
bool whole_number(const std::string& text, T& out) {
  const char* end = text.data() + text.size();
  const auto [stop, ec] = std::from_chars(text.data(), end, out);
  return !text.empty() && ec == std::errc() && stop == end;
}

// The words of a list separated by commas or blanks.
std::vector<std::string> list_words(std::string list) {
  std::replace(list.begin(), list.end(), ',', ' ');
  std::vector<std::string> words;
  std::size_t at = 0;
  while ((at = list.find_first_not_of(" \t", at)) != std::string::npos) {
    const std::size_t stop = std::min(list.find_first_of(" \t", at), list.size());
    words.push_back(list.substr(at, stop - at));
    at = stop;
  }
  return words;
}

// KEY = VALUE into `settings` (world.KEY or model.KEY), refusing a key given twice.
void add_setting(Settings& settings, const std::string& key, const std::string& value,
                 const std::string& what) {
  if (key.empty()) throw std::invalid_argument(what + ": a parameter without a name");
  for (const auto& [k, v] : settings)
    if (k == key) throw std::invalid_argument(what + "." + key + " given twice in this section");
  settings.emplace_back(key, value);
}

// A phase's `measure = NAME, ...` (srse-protocol(5), MEASURES): the names, each once. Whether
// the world has them is known once it is opened (run_experiment checks them then).
std::vector<std::string> measure_names(const std::string& value) {
  std::vector<std::string> names = list_words(value);
  if (names.empty()) throw std::invalid_argument("measure: expected steps, a counter of the world, choice or arrival");
  for (auto at = names.begin(); at != names.end(); ++at)
    if (std::find(names.begin(), at, *at) != at) throw std::invalid_argument("measure: '" + *at + "' given twice");
  return names;
}

}  // namespace

ProtocolSpec parse_protocol_file(const std::string& text, const std::string& file) {
  ProtocolSpec spec;
  spec.file = file;
  spec.name = std::filesystem::path(file).stem().string();
  enum { kTop, kExperiment, kGroup, kPhase } section = kTop;
  bool seen_experiment = false;
  int number = 0;
  std::vector<std::string> keys_here;  // the plain keys of the current section
  auto error = [&](const std::string& why) {
    return ProtocolError(file + ":" + std::to_string(number) + ": " + why);
  };
  if (text.compare(0, 3, "\xef\xbb\xbf") == 0)
    throw ProtocolError(file + ":1: the file starts with a UTF-8 byte-order mark (save it without one)");
  if (text.find('\0') != std::string::npos) throw ProtocolError(file + ":1: a protocol file is text (it holds a NUL byte)");
  const auto lines = setting_lines(text);
  for (const auto& [at, line] : lines) {
    number = at;
    if (line[0] == '[') {
      if (line.back() != ']') throw error("a section is '[experiment]', '[group NAME]' or '[phase A..B]', got '" + line + "'");
      const std::string inside = trim_blanks(line.substr(1, line.size() - 2));
      const auto space = inside.find_first_of(" \t");
      const std::string word = inside.substr(0, space);
      const std::string rest = space == std::string::npos ? std::string() : trim_blanks(inside.substr(space));
      keys_here.clear();
      if (word == "experiment" && rest.empty()) {
        if (seen_experiment) throw error("[experiment] given twice");
        if (!spec.groups.empty()) throw error("[experiment] comes before the groups");
        seen_experiment = true;
        section = kExperiment;
      } else if (word == "group") {
        if (rest.empty()) throw error("[group NAME]: a group needs a name");
        if (rest.find_first_of(",\"") != std::string::npos)
          throw error("[group " + rest + "]: a group's name holds no comma or quote (it is a CSV field)");
        for (const ProtocolGroup& g : spec.groups)
          if (g.name == rest) throw error("group '" + rest + "' given twice (also line " + std::to_string(g.line) + ")");
        if (!spec.groups.empty() && spec.groups.back().phases.empty())
          throw error("group '" + spec.groups.back().name + "' (line " + std::to_string(spec.groups.back().line) + ") has no [phase]");
        spec.groups.emplace_back().name = rest;
        spec.groups.back().line = number;
        section = kGroup;
      } else if (word == "phase") {
        if (spec.groups.empty()) throw error("[phase " + rest + "] before any [group NAME]");
        const auto dots = rest.find("..");
        ProtocolPhase p;
        p.line = number;
        if (dots == std::string::npos) {
          p.first = p.last = rest;  // one trial
        } else {
          p.first = trim_blanks(rest.substr(0, dots));
          p.last = trim_blanks(rest.substr(dots + 2));
        }
        if (p.first.empty() || p.last.empty())
          throw error("[phase " + rest + "]: expected [phase FIRST..LAST] (numbers, 'last', 'reward-trial+N')");
        p.phase.where = file + ":" + std::to_string(number);
        spec.groups.back().phases.push_back(std::move(p));
        section = kPhase;
      } else {
        throw error("unknown section [" + inside + "] (experiment, group NAME or phase A..B)");
      }
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw error("expected 'KEY = VALUE', got '" + line + "'");
    const std::string key = trim_blanks(line.substr(0, eq));
    const std::string value = trim_blanks(line.substr(eq + 1));
    if (section == kTop) throw error("'" + key + "' before any section ([experiment] first)");
    try {
      // world.KEY and model.KEY, in any section (model: groups and phases only).
      if (key.rfind("world.", 0) == 0) {
        Settings& into = section == kExperiment ? spec.world_params
                         : section == kGroup    ? spec.groups.back().world
                                                : spec.groups.back().phases.back().phase.world;
        add_setting(into, key.substr(6), value, "world");
        continue;
      }
      if (key.rfind("vary.", 0) == 0) {
        if (section != kExperiment) throw std::invalid_argument(key + ": variants are the experiment's ([experiment])");
        const std::string name = key.substr(5);
        if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-_") != std::string::npos)
          throw std::invalid_argument(key + ": a variant's name is lower-case letters, digits, '-' and '_'");
        if (name == "reward-trial") throw std::invalid_argument(key + ": reward-trial is the experiment's named trial");
        for (const auto& [n, values] : spec.variants)
          if (n == name) throw std::invalid_argument(key + " given twice");
        std::vector<std::string> values;
        for (const std::string& v : list_words(value)) {
          if (v.find_first_of("\"{}") != std::string::npos)
            throw std::invalid_argument(key + ": '" + v + "' holds a quote or a brace");
          if (std::find(values.begin(), values.end(), v) != values.end())
            throw std::invalid_argument(key + ": '" + v + "' given twice");
          values.push_back(v);
        }
        if (values.empty()) throw std::invalid_argument(key + ": no values (vary." + name + " = V1, V2, ...)");
        spec.variants.emplace_back(name, std::move(values));
        continue;
      }
      if (key.rfind("model.", 0) == 0) {
        if (section == kExperiment)
          throw std::invalid_argument(key + ": the experiment's model parameters are the command line's; "
                                      "set them in a group or a phase");
        Params check;
        set_model_param(check, key.substr(6), value);  // the name and the kind of its value
        Settings& into = section == kGroup ? spec.groups.back().model : spec.groups.back().phases.back().phase.model;
        add_setting(into, key.substr(6), value, "model");
        continue;
      }
    } catch (const std::invalid_argument& e) {
      throw error(e.what());
    }
    if (std::find(keys_here.begin(), keys_here.end(), key) != keys_here.end())
      throw error(key + " given twice in this section");
    keys_here.push_back(key);
    const auto count = [&](auto& out) {
      std::remove_reference_t<decltype(*out)> n{};
      if (!whole_number(value, n) || n == 0) throw error(key + ": expected a whole number >= 1, got '" + value + "'");
      out = n;
    };
    const auto reward = [&]() {
      try {
        return parse_protocol(value);
      } catch (const std::invalid_argument& e) {
        throw error(std::string("reward: ") + e.what());
      }
    };
    if (section == kExperiment) {
      if (key == "name") {
        if (value.empty() || value.find_first_of(",\"/ ") != std::string::npos)
          throw error("name: one word without commas, quotes or slashes, got '" + value + "'");
        spec.name = value;
      } else if (key == "world") {
        if (value.empty()) throw error("world: must not be empty");
        spec.world = value;
        spec.world_line = number;
      } else if (key == "plugin") {
        if (value.empty()) throw error("plugin: must not be empty");
        spec.plugin = value;
      } else if (key == "trials") {
        count(spec.trials);
      } else if (key == "animats") {
        count(spec.animats);
      } else if (key == "seed") {
        std::uint64_t n = 0;
        if (!whole_number(value, n)) throw error("seed: expected a whole number, got '" + value + "'");
        spec.seed = n;
      } else if (key == "max-steps") {
        count(spec.max_steps);
      } else if (key == "reward-trial") {
        count(spec.reward_trial);
        spec.reward_trial_line = number;
      } else if (key == "reward") {
        spec.reward = reward();
      } else if (key == "errors-per-day") {
        if (value != "yes" && value != "no") throw error("errors-per-day: expected yes or no, got '" + value + "'");
        spec.errors_per_day = value == "yes";
      } else if (key == "agents") {
        std::vector<AgentKind> agents;
        for (const std::string& word : list_words(value)) {
          if (word == "all") {
            agents.insert(agents.end(), {AgentKind::kSrse, AgentKind::kQ, AgentKind::kDynaQ});
            continue;
          }
          try {
            const AgentKind kind = parse_agent(word);
            if (std::find(agents.begin(), agents.end(), kind) != agents.end()) throw error("agents: " + word + " given twice");
            agents.push_back(kind);
          } catch (const std::invalid_argument& e) {
            throw error(std::string("agents: ") + e.what());
          }
        }
        if (agents.empty()) throw error("agents: expected srse, q, dyna-q or all");
        spec.agents = agents;
      } else {
        throw error("unknown key '" + key + "' in [experiment] (name, world, plugin, trials, animats, seed, "
                    "max-steps, agents, reward, reward-trial, errors-per-day, world.KEY, vary.NAME)");
      }
    } else if (section == kGroup) {
      ProtocolGroup& g = spec.groups.back();
      if (key == "label") {
        if (value.find('"') != std::string::npos) throw error("label: holds no double quote (it is a CSV field)");
        g.label = value;
      } else if (key == "animats") {
        count(g.animats);
        g.animats_line = number;
      } else if (key == "clones") {
        if (value.empty()) throw error("clones: 'none' or a group's name");
        if (value == g.name) throw error("clones: group '" + value + "' cannot be a clone of itself");
        g.clones = value;
        g.clones_line = number;
      } else {
        throw error("unknown key '" + key + "' in [group] (label, animats, clones, world.KEY, model.KEY)");
      }
    } else {
      GroupPhase& p = spec.groups.back().phases.back().phase;
      if (key == "goal") {
        // A token may hold a comma (a maze's loc:R,C); the goal is no CSV field.
        if (value.empty() || value.find_first_of(" \t\"") != std::string::npos)
          throw error("goal: 'end' or a sign 'tok&tok', got '" + value + "'");
        p.goal = value;
      } else if (key == "reward") {
        p.reward = reward();
      } else if (key == "measure") {
        try {
          p.measure = measure_names(value);
        } catch (const std::invalid_argument& e) {
          throw error(e.what());
        }
      } else {
        throw error("unknown key '" + key + "' in [phase] (goal, reward, measure, world.KEY, model.KEY)");
      }
    }
  }
  number = lines.empty() ? 1 : lines.back().first;
  if (!seen_experiment) throw error("no [experiment] section");
  if (spec.groups.empty()) throw error("no [group NAME] section");
  if (spec.groups.back().phases.empty()) {
    number = spec.groups.back().line;
    throw error("group '" + spec.groups.back().name + "' has no [phase]");
  }
  return spec;
}

namespace {

// A phase bound: N, `last`, or reward-trial, reward-trial+N, reward-trial-N.
std::uint64_t trial_bound(const std::string& text, std::uint32_t trials, std::optional<std::uint32_t> reward_trial,
                          const std::string& where) {
  const auto bad = [&](const std::string& why) { return ProtocolError(where + ": " + why); };
  std::uint64_t n = 0;
  if (text == "last") return trials;
  if (whole_number(text, n)) {
    if (n == 0) throw bad("trials are numbered from 1");
    return n;
  }
  const std::string name = "reward-trial";
  if (text.rfind(name, 0) != 0)
    throw bad("'" + text + "' is not a trial (a number, last, reward-trial, reward-trial+N or reward-trial-N)");
  if (!reward_trial) throw bad("'" + text + "': the experiment names no reward-trial");
  const std::string rest = text.substr(name.size());
  if (rest.empty()) return *reward_trial;
  std::uint64_t offset = 0;
  if ((rest[0] != '+' && rest[0] != '-') || !whole_number(rest.substr(1), offset))
    throw bad("'" + text + "' is not a trial (reward-trial+N or reward-trial-N)");
  if (rest[0] == '+') return *reward_trial + offset;
  // reward-trial-N may be 0 as a phase's last trial: the phase is then empty (reward from trial 1).
  if (offset > *reward_trial) throw bad("'" + text + "' is before trial 0 (reward-trial is " + std::to_string(*reward_trial) + ")");
  return *reward_trial - offset;
}

// `label` with each {reward-trial} replaced.
std::string fill_label(std::string label, std::optional<std::uint32_t> reward_trial, const std::string& where) {
  const std::string mark = "{reward-trial}";
  for (auto at = label.find(mark); at != std::string::npos; at = label.find(mark, at)) {
    if (!reward_trial) throw ProtocolError(where + ": label: {reward-trial}, but the experiment names no reward-trial");
    const std::string n = std::to_string(*reward_trial);
    label.replace(at, mark.size(), n);
    at += n.size();
  }
  return label;
}

// `text` with each {NAME} of the variants replaced by its value in `values`.
std::string with_variants(std::string text, const ProtocolSpec& spec, const std::vector<std::string>& values) {
  for (std::size_t i = 0; i < spec.variants.size(); ++i) {
    const std::string mark = "{" + spec.variants[i].first + "}";
    for (auto at = text.find(mark); at != std::string::npos; at = text.find(mark, at + values[i].size()))
      text.replace(at, mark.size(), values[i]);
  }
  return text;
}

Settings with_variants(Settings settings, const ProtocolSpec& spec, const std::vector<std::string>& values) {
  for (auto& [key, value] : settings) value = with_variants(value, spec, values);
  return settings;
}

}  // namespace


static std::vector<Group> protocol_groups_once(const ProtocolSpec& spec, std::uint32_t trials,
                                               std::optional<std::uint32_t> reward_trial);

namespace {

// Each group's count and seed set (Group::animats, ::seeds): a group of clones has the seeds of
// the group it names, followed to one that names none (the experiment's seeds) or says `none`
// (its own set, numbered by its place in the file from 1); a cycle, an unknown group or a count
// other than the seeds' owner's is refused at the `clones` (or `animats`) line.
void assign_seeds(const ProtocolSpec& spec, std::uint32_t animats, std::vector<Group>& groups) {
  const auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < spec.groups.size(); ++i)
      if (spec.groups[i].name == name) return i;
    return spec.groups.size();
  };
  const auto count_of = [&](const ProtocolGroup& g) { return g.animats.value_or(animats); };
  for (std::size_t i = 0; i < spec.groups.size(); ++i) {
    const ProtocolGroup& g = spec.groups[i];
    const auto at = [&](int line) { return spec.file + ":" + std::to_string(line) + ": group '" + g.name + "': "; };
    // Follow the chain of clones to the group that owns the seeds.
    std::size_t owner = i;
    std::vector<std::size_t> seen = {i};
    while (!spec.groups[owner].clones.empty() && spec.groups[owner].clones != "none") {
      const std::string& name = spec.groups[owner].clones;
      const std::size_t next = index_of(name);
      if (next == spec.groups.size())
        throw ProtocolError(spec.file + ":" + std::to_string(spec.groups[owner].clones_line) + ": clones: no group '" +
                            name + "' in the file");
      if (std::find(seen.begin(), seen.end(), next) != seen.end())
        throw ProtocolError(at(g.clones_line) + "clones: a cycle (group '" + name + "' is, through its clones, a clone of it)");
      seen.push_back(next);
      owner = next;
    }
    const ProtocolGroup& o = spec.groups[owner];
    groups[i].animats = g.animats.value_or(0);
    groups[i].seeds = o.clones == "none" ? static_cast<std::uint32_t>(owner + 1) : 0;
    if (owner != i && count_of(o) != count_of(g))
      throw ProtocolError(at(g.animats_line ? g.animats_line : g.clones_line) + "clones of group '" + o.name +
                          "' are as many as its " + std::to_string(count_of(o)) + " animats, not " +
                          std::to_string(count_of(g)));
    if (owner == i && o.clones.empty() && count_of(g) != animats)
      throw ProtocolError(at(g.animats_line) + "animats = " + std::to_string(count_of(g)) +
                          ", but its animats are clones of the experiment's " + std::to_string(animats) +
                          " (say clones = none, or clones = GROUP of as many)");
  }
}

}  // namespace

std::vector<Group> protocol_groups(const ProtocolSpec& spec, std::uint32_t trials, std::uint32_t animats,
                                   std::optional<std::uint32_t> reward_trial) {
  std::vector<Group> plain = protocol_groups_once(spec, trials, reward_trial);
  assign_seeds(spec, animats, plain);
  if (spec.variants.empty()) return plain;
  // Every combination of the variants' values, the first variant's outermost.
  std::vector<std::vector<std::string>> combinations = {{}};
  for (const auto& [name, values] : spec.variants) {
    std::vector<std::vector<std::string>> longer;
    for (const auto& c : combinations)
      for (const std::string& v : values) {
        longer.push_back(c);
        longer.back().push_back(v);
      }
    combinations = std::move(longer);
  }
  std::vector<Group> groups;
  for (const auto& values : combinations) {
    for (Group g : plain) {
      g.label = with_variants(g.label, spec, values);
      for (GroupPhase& p : g.phases) {
        p.goal = with_variants(p.goal, spec, values);
        p.world = with_variants(p.world, spec, values);
        p.model = with_variants(p.model, spec, values);
      }
      g.variant = values;
      groups.push_back(std::move(g));
    }
  }
  return groups;
}

static std::vector<Group> protocol_groups_once(const ProtocolSpec& spec, std::uint32_t trials,
                                               std::optional<std::uint32_t> reward_trial) {
  std::vector<Group> groups;
  for (const ProtocolGroup& pg : spec.groups) {
    const std::string group_where = spec.file + ":" + std::to_string(pg.line);
    Group g{pg.name, fill_label(pg.label.empty() ? pg.name : pg.label, reward_trial, group_where), {}};
    std::uint64_t next = 1;
    for (const ProtocolPhase& pp : pg.phases) {
      const std::string& where = pp.phase.where;
      const std::uint64_t first = trial_bound(pp.first, trials, reward_trial, where);
      const std::uint64_t last = trial_bound(pp.last, trials, reward_trial, where);
      const std::string range = "[phase " + std::to_string(first) + ".." + std::to_string(last) + "]";
      if (first == 0) throw ProtocolError(where + ": " + range + ": trials are numbered from 1");
      if (last + 1 == first && first == next) continue;  // an empty phase (e.g. 1..reward-trial-1 with reward-trial 1)
      if (first > last) throw ProtocolError(where + ": " + range + ": its first trial is after its last");
      if (first < next) throw ProtocolError(where + ": " + range + ": overlaps the phase before it (trials to " + std::to_string(next - 1) + ")");
      if (first > next) throw ProtocolError(where + ": " + range + ": trial " + std::to_string(next) + " is in no phase");
      if (last > trials) throw ProtocolError(where + ": " + range + ": past the last trial, " + std::to_string(trials));
      GroupPhase p = pp.phase;
      p.first = static_cast<std::uint32_t>(first);
      p.last = static_cast<std::uint32_t>(last);
      p.world = layered(pg.world, pp.phase.world);
      p.model = layered(pg.model, pp.phase.model);
      g.phases.push_back(std::move(p));
      next = last + 1;
    }
    if (next != std::uint64_t(trials) + 1)
      throw ProtocolError(spec.file + ":" + std::to_string(pg.phases.back().line) + ": group '" + pg.name +
                          "': trials " + std::to_string(next) + ".." + std::to_string(trials) + " are in no phase");
    groups.push_back(std::move(g));
  }
  return groups;
}

}  // namespace srse
