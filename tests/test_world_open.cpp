// tests/test_world_open.cpp — the one way a world is opened (WorldSource, run/plugin_loader.hpp):
// world parameters reach every world srse makes, resume and replay use the saved ones, and a
// world that declares a token name twice is refused. Through the srse executable where the
// point is the command's own code path.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "io/replay.hpp"
#include "test_support.hpp"

using namespace srse;
namespace fs = std::filesystem;

namespace {

struct Ran {
  int status = -1;
  std::string out;  // standard output and standard error
};

// `srse ARGS` run from the source root (the recorded world file is named relative to it).
Ran srse_cli(const std::string& args) {
  const std::string cmd =
      "cd '" + test::source_dir().string() + "' && '" + SRSE_EXE + "' " + args + " 2>&1";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  Ran r;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// The value after "final state hash: " in a run's or resume's summary.
std::string final_hash(const std::string& out) {
  const auto at = out.find("final state hash: ");
  REQUIRE(at != std::string::npos);
  return out.substr(at + 18, 16);
}

const std::string kMaze = "worlds/latent-33.maze";  // its file says `mask: walls`

}  // namespace

TEST_CASE("open: a replay recorded with --param verifies, and would not without it", "[open]") {
  const test::PrivateDir dir;
  const std::string srr = dir.path + "/none.srr";
  const Ran run = srse_cli("run " + kMaze + " --param mask=none --trials 3 --seed 3 -q --record '" + srr + "'");
  REQUIRE(run.status == 0);
  const Ran verified = srse_cli("replay --verify '" + srr + "'");
  CHECK(verified.status == 0);
  CHECK(verified.out.rfind("verified ", 0) == 0);

  // The same file with the parameter dropped from its saved run: the replay opens the world
  // with the file's own mask: walls, and the recorded hashes no longer match.
  FrameHeader header;
  ReplayData data = decode_replay(read_file(srr), &header);
  REQUIRE(data.run.world_params == std::vector<std::pair<std::string, std::string>>{{"mask", "none"}});
  data.run.world_params.clear();
  const std::string dropped = dir.path + "/dropped.srr";
  std::ofstream(dropped, std::ios::binary) << encode_replay(data, header);
  const Ran diverged = srse_cli("replay --verify '" + dropped + "'");
  CHECK(diverged.status == 1);
  CHECK(diverged.out.find(": diverged at event ") != std::string::npos);
}

TEST_CASE("open: resume continues with the checkpoint's --param", "[open]") {
  const test::PrivateDir dir;
  const std::string srck = dir.path + "/none.srck";
  const std::string common = " --trials 4 --seed 3 -q";
  const Ran whole = srse_cli("run " + kMaze + " --param mask=none" + common);
  const Ran walls = srse_cli("run " + kMaze + common);
  REQUIRE(whole.status == 0);
  REQUIRE(walls.status == 0);
  REQUIRE(final_hash(whole.out) != final_hash(walls.out));  // the parameter changes the run

  REQUIRE(srse_cli("run " + kMaze + " --param mask=none --trials 2 --seed 3 -q --checkpoint '" + srck + "'").status == 0);
  const Ran resumed = srse_cli("resume '" + srck + "' --trials 4 -q");
  REQUIRE(resumed.status == 0);
  CHECK(final_hash(resumed.out) == final_hash(whole.out));
}

TEST_CASE("open: run, view and experiment pass --param to the world", "[open]") {
  const test::PrivateDir dir;
  const std::string keys = dir.path + "/empty.keys";
  std::ofstream(keys).flush();
  const std::string refused = "srse: plugin grid-maze: parameter mask: 'sometimes' is not walls or none\n";
  CHECK(srse_cli("run " + kMaze + " --param mask=sometimes").out == refused);
  CHECK(srse_cli("view " + kMaze + " --param mask=sometimes --keys '" + keys + "'").out == refused);
  CHECK(srse_cli("experiment latent-learning --animats 1 --trials 2 --reward-trial 2 --no-plot --world " +
                 kMaze + " --param mask=sometimes --out '" + dir.path + "/exp'")
            .out == refused);
}

TEST_CASE("open: a world that declares a token name twice is refused", "[open]") {
  const test::PrivateDir dir;
  const std::string world = dir.path + "/dup.world";
  std::ofstream(world) << "plugin: dup-tokens\n";
  const fs::path plugin = fs::path(SRSE_TEST_PLUGIN_DIR) / "dup_tokens.so";
  const std::string message =
      "plugin dup-tokens: token name 'mid' is declared twice (tokens 1 and 3 of info().tokens); "
      "token names must be unique";
  CHECK_THROWS_MATCHES(WorldSource::open(world, plugin.string())->create(1), PluginError,
                       Catch::Matchers::Message(message));
  const Ran r = srse_cli("run '" + world + "' --plugin '" + plugin.string() + "'");
  CHECK(r.status == 1);
  CHECK(r.out == "srse: " + message + "\n");
}
