// srse inspect --json, parsed with the same JSON library that writes it: well-formed whatever the
// file name, the header and counts agree with the file, and "state" shows every field of the
// saved state's field list.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/replay.hpp"
#include "test_support.hpp"

using namespace srse;
namespace fs = std::filesystem;

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

using test::srse_output;

nlohmann::ordered_json inspect_json(const fs::path& file) {
  return nlohmann::ordered_json::parse(srse_output("inspect --json " + quoted(file.string())));
}

template <class T>
std::vector<std::string> field_names() {
  std::vector<std::string> names;
  T probe{};
  for_each_saved_field(probe, [&](const char* name, auto&, auto) { names.push_back(name); });
  return names;
}

std::vector<std::string> keys(const nlohmann::ordered_json& object) {
  std::vector<std::string> k;
  for (const auto& [key, value] : object.items()) k.push_back(key);
  return k;
}

}  // namespace

TEST_CASE("inspect --json is well-formed and shows every field of the state") {
  const test::PrivateDir dir;
  // A name that needs escaping in JSON (a quote, a backslash, a tab).
  const fs::path file = fs::path(dir.path) / "a \"quoted\"\\\tname.srr";
  fs::copy_file(test::source_dir() / "replays" / "valenced.srr", file);
  const nlohmann::ordered_json j = inspect_json(file);
  CHECK(j["file"] == file.string());
  CHECK(j["kind"] == "replay");
  CHECK(j["bytes"] == fs::file_size(file));
  FrameHeader h;
  const ReplayData d = decode_replay(read_file(file), &h);
  CHECK(j["header"]["plugin"] == h.plugin_name);
  CHECK(j["header"]["format_version"] == h.format_version);
  CHECK(j["counts"]["events"] == d.events.size());
  const Agent& last = d.checkpoints.empty() ? d.initial.agent : d.checkpoints.back().state.agent;
  CHECK(j["counts"]["hypotheses"] == last.hypotheses().size());
  CHECK(j["hypotheses"].size() == last.hypotheses().size());
  // The whole state, in saved order, at every level (the agent's components in place).
  CHECK(keys(j["state"]) == field_names<AnimatState>());
  CHECK(keys(j["state"]["agent"]) == field_names<Agent>());
  // The keys srse inspect --json has shown since format 4 (the agent's saved order).
  CHECK(keys(j["state"]["agent"]) ==
        std::vector<std::string>{"params", "response_cost", "rng_state", "rng_increment", "tokens",
                                 "token_seen", "signs", "hypotheses", "goals", "goal_sequence", "rules",
                                 "trace", "dpm", "dpm_dirty", "dpm_goal", "pending", "best_level",
                                 "predicted_at", "active_at", "step", "in_step", "tokens_now", "active",
                                 "novel", "corroborations", "created", "predicted_now", "temporal_tokens",
                                 "free_hypotheses", "active_count", "studies", "study_marks",
                                 "differentiated_count", "discarded_count", "evicted_count",
                                 "differentiated_now", "removed_now", "kept_arcs", "response_taken",
                                 "response_followed", "chance_base", "attempts", "progress", "suspended",
                                 "episode_goal"});
  CHECK(keys(j["state"]["agent"]["params"]) == field_names<Params>());
  CHECK(keys(j["state"]["agent"]["hypotheses"][0]) == field_names<Hypothesis>());
  CHECK(keys(j["run"]) == field_names<RunConfig>());
  CHECK(j["state"]["agent"]["step"] == last.step());
  CHECK(j["state"]["agent"]["hypotheses"][0]["cm"].get<double>() == last.hypotheses().all()[0].cm);
}

TEST_CASE("inspect shows the world parameters, as text and JSON") {
  const test::PrivateDir dir;
  const fs::path srck = fs::path(dir.path) / "params.srck";
  const fs::path srr = fs::path(dir.path) / "params.srr";
  srse_output("run " + quoted(test::latent_maze().string()) +
              " --trials 1 -q --param mask=none --checkpoint " +
              quoted(srck.string()) + " --record " + quoted(srr.string()));
  for (const fs::path& file : {srck, srr}) {
    const nlohmann::ordered_json j = inspect_json(file);
    CHECK(j["run"]["world_params"] ==
          nlohmann::ordered_json::array({{"mask", "none"}}));
    CHECK(srse_output("inspect " + quoted(file.string())).find("\nworld params:    mask=none\n") !=
          std::string::npos);
  }
  // A run without any.
  const fs::path shipped = test::source_dir() / "replays" / "valenced.srr";
  CHECK(inspect_json(shipped)["run"]["world_params"] == nlohmann::ordered_json::array());
  CHECK(srse_output("inspect " + quoted(shipped.string())).find("\nworld params:    (none)\n") !=
        std::string::npos);
}

namespace {

std::vector<std::string> split_sign(const std::string& sign) {
  std::vector<std::string> tokens;
  std::size_t from = 0;
  for (std::size_t at; (at = sign.find('&', from)) != std::string::npos; from = at + 1)
    tokens.push_back(sign.substr(from, at - from));
  tokens.push_back(sign.substr(from));
  return tokens;
}

bool has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

}  // namespace

TEST_CASE("inspect shows hypothesis management: ids with gaps, classes, parents, extra tokens") {
  const test::PrivateDir dir;
  const fs::path srck = fs::path(dir.path) / "aliased.srck";
  // Differentiation is srse run's default; the aliased maze makes some hypotheses partial.
  srse_output("run " + quoted((test::source_dir() / "worlds" / "aliased-corridors.maze").string()) +
              " --trials 6 --goal end -q --checkpoint " + quoted(srck.string()));
  const nlohmann::ordered_json j = inspect_json(srck);
  const auto& state = j["state"]["agent"];
  const auto& m = j["management"];
  CHECK(m["differentiation"] == true);
  CHECK(m["differentiated"] == state["differentiated_count"]);
  CHECK(m["discarded"] == state["discarded_count"]);
  CHECK(m["evicted"] == state["evicted_count"]);
  REQUIRE(m["differentiated"].get<std::uint64_t>() > 0);
  REQUIRE(m["discarded"].get<std::uint64_t>() > 0);
  CHECK(m["free_ids"] == state["free_hypotheses"]);
  CHECK(m["studies"].size() == state["studies"].size());
  CHECK(m["temporal_tokens"].size() == state["temporal_tokens"].size());
  CHECK(m["removed_now"].size() == state["removed_now"].size());

  // The ids are the ones not free, ascending, below hypotheses + free.
  const auto& hyps = j["hypotheses"];
  REQUIRE(hyps.size() == state["hypotheses"].size());
  const auto free_ids = m["free_ids"].get<std::vector<std::uint32_t>>();
  std::vector<std::uint32_t> expected_ids;
  for (std::uint32_t id = 0; expected_ids.size() < hyps.size(); ++id)
    if (!std::binary_search(free_ids.begin(), free_ids.end(), id)) expected_ids.push_back(id);
  std::vector<std::uint32_t> ids;
  std::map<std::uint32_t, nlohmann::ordered_json> by_id;
  for (const auto& h : hyps) {
    ids.push_back(h["id"].get<std::uint32_t>());
    by_id[ids.back()] = h;
  }
  CHECK(ids == expected_ids);

  // Each class follows from the hypothesis's own counts, chance rate and the saved params.
  const auto& params = state["params"];
  const double min_evidence = params["min_evidence"].get<double>();
  const double reliable = params["reliable_rate"].get<double>();
  const double margin = params["chance_margin"].get<double>();
  std::map<std::string, std::size_t> classes;
  for (const auto& h : hyps) {
    const double n = h["activations"].get<double>(), k = h["successes"].get<double>();
    const std::string expected = n < min_evidence             ? "unjudged"
                                 : k / n >= reliable           ? "reliable"
                                 : k / n <= h["chance_rate"].get<double>() + margin ? "at-chance"
                                                                                      : "partial";
    CHECK(h["class"] == expected);
    ++classes[h["class"].get<std::string>()];
  }
  for (const auto& [name, count] : m["classes"].items()) CHECK(classes[name] == count.get<std::size_t>());

  // Some hypothesis was differentiated from a live parent: its extra tokens are in its own s1
  // and not in its parent's, and its s1 is the parent's plus them.
  std::size_t children = 0;
  std::string text_line;
  for (const auto& h : hyps) {
    if (h["parent"].is_null()) {
      CHECK(h["extra_tokens"].empty());
      continue;
    }
    const auto parent = h["parent"].get<std::uint32_t>();
    REQUIRE(by_id.count(parent) == 1);
    const auto mine = split_sign(h["s1"].get<std::string>());
    const auto theirs = split_sign(by_id[parent]["s1"].get<std::string>());
    const auto extra = h["extra_tokens"].get<std::vector<std::string>>();
    REQUIRE_FALSE(extra.empty());
    for (const std::string& t : extra) {
      CHECK(has(mine, t));
      CHECK_FALSE(has(theirs, t));
    }
    for (const std::string& t : theirs) CHECK(has(mine, t));
    CHECK(mine.size() == theirs.size() + extra.size());
    CHECK(h["r1"] == by_id[parent]["r1"]);
    CHECK(h["s2"] == by_id[parent]["s2"]);
    if (children++ == 0) {
      text_line = std::to_string(h["id"].get<std::uint32_t>()) + ": " + h["s1"].get<std::string>() + " + ";
      text_line += std::to_string(h["r1"].get<std::uint32_t>());
      std::string tail = "  " + h["class"].get<std::string>() + "  parent " + std::to_string(parent) + " +";
      for (const std::string& t : extra) tail += " " + t;
      text_line += "|" + tail + "\n";
    }
  }
  CHECK(children > 0);
  // The text form shows the same hypothesis with its class and parent.
  const std::string text = srse_output("inspect " + quoted(srck.string()));
  const std::string head = text_line.substr(0, text_line.find('|'));
  const std::string tail = text_line.substr(text_line.find('|') + 1);
  const auto at = text.find("\n" + head);
  REQUIRE(at != std::string::npos);
  const std::string line = text.substr(at + 1, text.find('\n', at + 1) - at);
  CHECK(line.size() > tail.size());
  CHECK(line.substr(line.size() - tail.size()) == tail);
  CHECK(text.find("\nmanagement:      differentiation on, " +
                  std::to_string(m["differentiated"].get<std::uint64_t>()) + " differentiated, ") !=
        std::string::npos);
}
