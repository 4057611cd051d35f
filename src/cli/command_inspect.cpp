// srse inspect — a checkpoint's or a replay's header and contents, as text or JSON
// (srse-inspect(1), srse-files(5)). The JSON is written with nlohmann-json; its "state" object
// is the saved state's own field list (core/fields.hpp), so every field shows.
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/state_json.hpp"
#include "io/checkpoint.hpp"
#include "io/replay.hpp"
#include "run/world_calls.hpp"

namespace srse::cli {

namespace {

using nlohmann::ordered_json;

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// What a file holds, once read and checked.
struct Contents {
  bool replay = false;
  std::size_t bytes = 0;
  FrameHeader header;
  RunConfig run;
  AnimatState state;  // the checkpoint's, or the replay's last stored state (checked as read)
  std::size_t events = 0, checkpoints = 0;
  /// The world's counters in the saved state (World::counters()), read from the world restored
  /// from it; when it cannot be (its file moved or changed, its plugin not found), `no_counters`
  /// says why.
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  std::string no_counters;
};

// The saved world's counters: the world restored as srse resume restores it, then asked.
void read_counters(Contents& c) {
  try {
    const std::unique_ptr<Animat> animat = restore_animat(Checkpoint{c.header, c.run, c.state});
    animat->calls().counters(c.counters, animat->agent().step());
  } catch (const std::exception& e) {
    c.counters.clear();
    c.no_counters = e.what();
  }
}

// A sign as its token names joined with '&' (temporal tokens as base@-lag).
std::string sign_name(const Agent& agent, SignId s) {
  std::string n;
  for (TokenId t : agent.signs().items(s)) n += (n.empty() ? "" : "&") + agent.signs().token_name(t);
  return n;
}

// Live hypothesis ids, ascending (ids of removed hypotheses are gaps).
std::vector<HypothesisId> live_ids(const Agent& agent) {
  std::vector<HypothesisId> ids;
  for (std::size_t h = 0; h < agent.hypotheses().id_end(); ++h)
    if (agent.hypotheses().alive(static_cast<HypothesisId>(h))) ids.push_back(static_cast<HypothesisId>(h));
  return ids;
}

Contents read_contents(const std::string& file) {
  Contents c;
  try {
    const std::string image = read_frame_file(file);
    c.bytes = image.size();
    c.replay = image.compare(0, 8, kReplayMagic) == 0;
    if (c.replay) {
      ReplayData d = decode_replay(image, &c.header);
      c.events = d.events.size();
      c.checkpoints = d.checkpoints.size();
      c.state = d.checkpoints.empty() ? d.initial : d.checkpoints.back().state;
      c.run = d.run;
    } else {
      Checkpoint k = decode_checkpoint(image);
      c.header = k.header;
      c.state = std::move(k.animat);
      c.run = k.run;
    }
  } catch (const FormatError& e) {
    throw FormatError(file + ": " + e.what());
  }
  return c;
}

void print_text(const std::string& file, const Contents& c) {
  const FrameHeader& h = c.header;
  const Agent& agent = c.state.agent;
  std::printf("file:            %s (%s, %zu bytes)\n", file.c_str(), c.replay ? "replay" : "checkpoint",
              c.bytes);
  std::printf("format version:  %u\nsrse version:    %s\nplugin:          %s %s\n", h.format_version,
              h.srse_version.c_str(), h.plugin_name.c_str(), h.plugin_version.c_str());
  std::string params;  // as they were given to --param, in that order
  for (const auto& [key, value] : c.run.world_params)
    params += (params.empty() ? "" : " ") + key + "=" + value;
  std::printf("world:           %s (hash %s)\nworld params:    %s\nseed:            %llu\n",
              c.run.world_file.c_str(), hex(h.world_hash).c_str(),
              params.empty() ? "(none)" : params.c_str(), static_cast<unsigned long long>(c.run.seed));
  // The run's settings, which resume (and a replay) go on with, checked when the file is read.
  const RunConfig& run = c.run;
  std::printf("run:             %llu trials, at most %llu steps each, goal %s",
              static_cast<unsigned long long>(run.trials), static_cast<unsigned long long>(run.max_steps),
              run.goal.empty() ? "(none)" : run.goal.c_str());
  if (!run.goal.empty()) std::printf(" from trial %llu", static_cast<unsigned long long>(run.goal_from_trial));
  if (run.checkpoint_every != 0)
    std::printf(", a checkpoint every %llu steps", static_cast<unsigned long long>(run.checkpoint_every));
  std::printf("\n");
  std::printf("payload:         %llu bytes, checksum %s\n",
              static_cast<unsigned long long>(h.payload_length), hex(h.payload_checksum).c_str());
  if (c.replay) std::printf("events:          %zu (%zu seeking checkpoints)\n", c.events, c.checkpoints);
  std::printf("%s trials done %llu, agent step %llu, signs %zu, hypotheses %zu, goals %zu\n",
              c.replay ? "last stored state:" : "state:",
              static_cast<unsigned long long>(c.state.trials_done), static_cast<unsigned long long>(agent.step()),
              agent.signs().size(), agent.hypotheses().size(), agent.goals().goals().size());
  std::string counts;
  for (const auto& [name, value] : c.counters) counts += (counts.empty() ? "" : ", ") + name + " " + std::to_string(value);
  std::printf("world counters:  %s\n", !c.no_counters.empty() ? ("(not read: " + c.no_counters + ")").c_str()
                                        : counts.empty()        ? "(none)"
                                                                : counts.c_str());
  const Census census = agent.census();
  std::printf("management:      differentiation %s, %llu differentiated, %llu discarded, %llu evicted\n",
              agent.params().differentiation ? "on" : "off",
              static_cast<unsigned long long>(agent.differentiated_count()),
              static_cast<unsigned long long>(agent.discarded_count()),
              static_cast<unsigned long long>(agent.evicted_count()));
  std::printf("classes:         %zu unjudged, %zu reliable, %zu partial, %zu at-chance\n",
              census[HypothesisClass::kUnjudged], census[HypothesisClass::kReliable],
              census[HypothesisClass::kPartial], census[HypothesisClass::kAtChance]);
  // One line per hypothesis: id, the hypothesis, Cm, successes/activations, class, parent.
  for (HypothesisId id : live_ids(agent)) {
    const Hypothesis x = agent.hypotheses()[id];
    std::string parent;
    if (x.parent != kNone) {
      parent = "  parent " + std::to_string(x.parent) + " +";
      for (TokenId t : agent.extra_tokens(id)) parent += " " + agent.signs().token_name(t);
    }
    std::printf("%u: %s + %u ->%u %s  cm %.17g  %u/%u  %s%s\n", id, sign_name(agent, x.s1).c_str(),
                x.r1, x.delay, sign_name(agent, x.s2).c_str(), x.cm, x.successes, x.activations,
                class_name(agent.classify(id)), parent.c_str());
  }
}

ordered_json to_json(const std::string& file, const Contents& c) {
  const FrameHeader& h = c.header;
  const Agent& agent = c.state.agent;
  const auto names = [&](const std::vector<TokenId>& tokens) {
    ordered_json n = ordered_json::array();
    for (TokenId t : tokens) n.push_back(agent.signs().token_name(t));
    return n;
  };
  const auto hypothesis = [&](HypothesisId id, const Hypothesis& x) {
    return ordered_json{{"id", id}, {"s1", sign_name(agent, x.s1)}, {"r1", x.r1},
                        {"s2", sign_name(agent, x.s2)}, {"t", x.delay}, {"cm", x.cm},
                        {"activations", x.activations}, {"successes", x.successes},
                        {"created", x.created}};
  };
  ordered_json j;
  j["file"] = file;
  j["kind"] = c.replay ? "replay" : "checkpoint";
  j["bytes"] = c.bytes;
  j["header"] = {{"format_version", h.format_version}, {"srse_version", h.srse_version},
                 {"plugin", h.plugin_name},           {"plugin_version", h.plugin_version},
                 {"world_hash", hex(h.world_hash)},   {"payload_length", h.payload_length},
                 {"payload_checksum", hex(h.payload_checksum)}};
  j["run"] = state_json(c.run);
  j["counts"] = {{"events", c.events},          {"checkpoints", c.checkpoints},
                 {"trials_done", c.state.trials_done}, {"agent_step", agent.step()},
                 {"tokens", agent.signs().token_count()}, {"signs", agent.signs().size()},
                 {"hypotheses", agent.hypotheses().size()}, {"goals", agent.goals().goals().size()},
                 {"pending", agent.pending().size()}};
  // The world's counters in the saved state, by name in the world's order; null when the world
  // cannot be restored (srse-inspect(1)).
  ordered_json counters = ordered_json::object();
  for (const auto& [name, value] : c.counters) counters[name] = value;
  j["world_counters"] = c.no_counters.empty() ? counters : ordered_json(nullptr);
  ordered_json hyps = ordered_json::array();
  for (HypothesisId id : live_ids(agent)) {
    const Hypothesis x = agent.hypotheses()[id];
    ordered_json o = hypothesis(id, x);
    o["class"] = class_name(agent.classify(id));
    o["chance_rate"] = agent.chance_rate(id);
    o["parent"] = x.parent == kNone ? ordered_json(nullptr) : ordered_json(x.parent);
    o["extra_tokens"] = names(agent.extra_tokens(id));
    hyps.push_back(std::move(o));
  }
  j["hypotheses"] = std::move(hyps);
  const Census census = agent.census();
  ordered_json m;
  m["differentiation"] = agent.params().differentiation;
  m["differentiated"] = agent.differentiated_count();
  m["discarded"] = agent.discarded_count();
  m["evicted"] = agent.evicted_count();
  m["classes"] = ordered_json::object();
  for (std::size_t k = 0; k < kHypothesisClassCount; ++k)
    m["classes"][class_name(static_cast<HypothesisClass>(k))] = census.count[k];
  m["free_ids"] = agent.hypotheses().free_ids();
  ordered_json temporal = ordered_json::array();
  for (const TemporalToken& t : agent.signs().temporal_tokens())
    temporal.push_back({{"token", agent.signs().token_name(t.token)},
                        {"base", agent.signs().token_name(t.base)}, {"lag", t.lag}});
  m["temporal_tokens"] = std::move(temporal);
  ordered_json studies = ordered_json::array();
  for (const Study& st : agent.studies()) {
    ordered_json candidates = ordered_json::array();
    for (const Candidate& f : st.candidates)
      candidates.push_back({{"token", agent.signs().token_name(f.token)}, {"lag", f.lag},
                            {"successes", f.successes}, {"failures", f.failures}});
    studies.push_back({{"hypothesis", st.hypothesis}, {"successes", st.successes},
                       {"failures", st.failures}, {"candidates", std::move(candidates)}});
  }
  m["studies"] = std::move(studies);
  m["differentiated_now"] = agent.differentiated();
  ordered_json removed = ordered_json::array();
  for (const Removal& r : agent.removed()) {
    ordered_json o = hypothesis(r.id, r.hypothesis);
    o["evicted"] = r.evicted;
    removed.push_back(std::move(o));
  }
  m["removed_now"] = std::move(removed);
  j["management"] = std::move(m);
  j["state"] = state_json(c.state);
  return j;
}

struct InspectCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    auto o = command_options();
    o.add_options()
        ("json", po::bool_switch(&json_),
         "print JSON: header, run, counts, every hypothesis, hypothesis management and the whole "
         "saved state");
    if (!parse_with_file("inspect", "FILE.srck|FILE.srr", o, file_, args)) return false;
    if (file_.empty()) throw UsageError("missing FILE (see srse inspect --help)");
    return true;
  }
  int run() override {
    Contents c = read_contents(file_);
    read_counters(c);
    // Bytes that are not UTF-8 (a file name, a token) become U+FFFD: the output stays JSON.
    if (json_)
      std::printf("%s\n", to_json(file_, c).dump(2, ' ', false, ordered_json::error_handler_t::replace).c_str());
    else print_text(file_, c);
    return 0;
  }

 private:
  std::string file_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_inspect_command() { return std::make_unique<InspectCommand>(); }

}  // namespace srse::cli
