// srse inspect --json, parsed with the same JSON library that writes it: well-formed whatever the
// file name, the header and counts agree with the file, and "state" shows every field of the
// saved state's field list.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "io/replay.hpp"
#include "test_support.hpp"

using namespace srse;
namespace fs = std::filesystem;

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// The standard output of `srse ARGS`, which must succeed.
std::string srse_output(const std::string& args) {
  const std::string cmd = std::string(SRSE_EXE) + " " + args;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  REQUIRE(::pclose(p) == 0);
  return out;
}

nlohmann::ordered_json inspect_json(const fs::path& file) {
  return nlohmann::ordered_json::parse(srse_output("inspect --json " + quoted(file.string())));
}

template <class T>
std::vector<std::string> field_names() {
  std::vector<std::string> names;
  T probe{};
  for_each_field(probe, [&](const char* name, auto&, auto...) { names.push_back(name); });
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
  const AgentState& last = d.checkpoints.empty() ? d.initial.agent : d.checkpoints.back().state.agent;
  CHECK(j["counts"]["hypotheses"] == last.hypotheses.size());
  CHECK(j["hypotheses"].size() == last.hypotheses.size());
  // The whole state, in field-list order, at every level.
  CHECK(keys(j["state"]) == field_names<AnimatState>());
  CHECK(keys(j["state"]["agent"]) == field_names<AgentState>());
  CHECK(keys(j["state"]["agent"]["params"]) == field_names<Params>());
  CHECK(keys(j["state"]["agent"]["hypotheses"][0]) == field_names<Hypothesis>());
  CHECK(keys(j["run"]) == field_names<RunConfig>());
  CHECK(j["state"]["agent"]["step"] == last.step);
  CHECK(j["state"]["agent"]["hypotheses"][0]["cm"].get<double>() == last.hypotheses[0].cm);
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
