// run/sweep: the grid's order, the shards' partition, the shard file's round trip and its
// refusals, and merge = the unsharded CSV for every N.
#include <catch2/catch.hpp>

#include <set>

#include "io/frame.hpp"
#include "run/sweep.hpp"

using namespace srse;

namespace {

const char* const kSpec =
    "# three axes\n"
    "experiment = vlpb\n"
    "[options]\n"
    "animats = 2\n"
    "param = a=1\n"
    "param = b=2\n"
    "[axes]\n"
    "alpha = 0.1, 0.2\n"
    "seed = 1, 2, 3\n"
    "beta = 0.5, 0.25\n";

// A shard of `spec` with made-up rows: point i has i % 3 + 1 rows.
Shard make_shard(const SweepSpec& spec, ShardId id) {
  Shard s;
  s.version = "0.1.0";
  s.spec_hash = fnv1a(spec.canonical());
  s.id = id;
  s.points = spec.points();
  s.indices = shard_points(id, s.points);
  s.header = sweep_header({"alpha", "seed", "beta"}, "experiment,mean");
  for (auto i : s.indices) {
    std::string rows;
    for (std::uint64_t r = 0; r <= i % 3; ++r) rows += "vlpb," + std::to_string(i * 10 + r) + "\n";
    s.rows.push_back(sweep_rows(i, spec.values(i), rows));
  }
  return s;
}

}  // namespace

TEST_CASE("the grid is the row-major product of the axes, the last fastest") {
  const SweepSpec spec = parse_sweep_spec(kSpec, "g.ini");
  REQUIRE(spec.points() == 12);
  std::uint64_t i = 0;
  for (const char* a : {"0.1", "0.2"})
    for (const char* s : {"1", "2", "3"})
      for (const char* b : {"0.5", "0.25"}) {
        CHECK(spec.values(i) == std::vector<std::string>{a, s, b});
        ++i;
      }
  CHECK(spec.arguments(5) == std::vector<std::string>{"vlpb", "--animats=2", "--param=a=1", "--param=b=2",
                                                       "--alpha=0.1", "--seed=3", "--beta=0.25"});
}

TEST_CASE("the shards partition the points, point i in shard i mod N") {
  for (std::uint64_t points : {1u, 5u, 12u}) {
    for (std::uint64_t n : {1u, 2u, 3u, 7u, 20u}) {
      std::set<std::uint64_t> seen;
      for (std::uint64_t k = 0; k < n; ++k)
        for (auto i : shard_points({k, n}, points)) {
          CHECK(i % n == k);
          CHECK(seen.insert(i).second);
        }
      CHECK(seen.size() == points);
    }
  }
}

TEST_CASE("the spec's hash follows what the points run, not its layout") {
  const auto base = parse_sweep_spec(kSpec, "g.ini").canonical();
  std::string relaid = kSpec;
  relaid.replace(relaid.find("alpha = 0.1, 0.2"), 16, "  alpha=0.1 ,0.2  ");
  CHECK(parse_sweep_spec("; another comment\n" + relaid, "h.ini").canonical() == base);
  std::string other = kSpec;
  other.replace(other.find("0.25"), 4, "0.26");
  CHECK(parse_sweep_spec(other, "g.ini").canonical() != base);
  other = kSpec;
  other.replace(other.find("b=2"), 3, "b=3");
  CHECK(parse_sweep_spec(other, "g.ini").canonical() != base);
}

TEST_CASE("a bad spec names its line") {
  auto error_of = [](const std::string& text) {
    try {
      (void)parse_sweep_spec(text, "s.ini");
    } catch (const SweepSpecError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(error_of("experiment = vlpb\n[axes]\nseed =\n") == "s.ini:3: axis seed: no values");
  CHECK(error_of("experiment = vlpb\n\n[axes]\nseed = 1,\n") == "s.ini:4: axis seed: empty value in '1,'");
  CHECK(error_of("experiment = vlpb\n[axes]\nSeed = 1\n").rfind("s.ini:3: 'Seed' is not an option name", 0) == 0);
  CHECK(error_of("experiment = vlpb\n[options]\nno-plot\n").rfind("s.ini:3: --no-plot:", 0) == 0);
  const auto spec = parse_sweep_spec(kSpec, "g.ini");
  CHECK(spec.where("--beta: must be in [0, 1]") == "g.ini:10: ");
  CHECK(spec.where("unrecognised option '--param'") == "g.ini:5: ");
  CHECK(spec.where("--betax is not one") == "g.ini:2: ");
}

TEST_CASE("merging the shards of any N gives the one-shard CSV") {
  const SweepSpec spec = parse_sweep_spec(kSpec, "g.ini");
  const std::string whole = merge_shards({make_shard(spec, {0, 1})}, {"whole"});
  CHECK(whole.rfind("point,--alpha,--seed,--beta,experiment,mean\n0,0.1,1,0.5,vlpb,0\n1,0.1,1,0.25,vlpb,10\n", 0) == 0);
  for (std::uint64_t n : {1u, 2u, 3u, 5u, 12u, 13u, 40u}) {
    std::vector<Shard> shards;
    std::vector<std::string> names;
    for (std::uint64_t k = n; k-- > 0;) {  // in reverse: the order of the files does not matter
      shards.push_back(parse_shard_file(format_shard(make_shard(spec, {k, n}), fnv1a), fnv1a));
      names.push_back("shard" + std::to_string(k));
    }
    CHECK(merge_shards(shards, names) == whole);
    if (n > 1) {
      auto missing = shards;
      missing.erase(missing.begin() + 1);
      CHECK_THROWS_WITH(merge_shards(missing, names), Catch::Contains("missing shard " + std::to_string(n - 2) + "/"));
      auto twice = shards;
      twice.push_back(shards[0]);
      auto twice_names = names;
      twice_names.push_back("again");
      CHECK_THROWS_WITH(merge_shards(twice, twice_names), Catch::StartsWith("again: shard ") && Catch::Contains("given twice"));
    }
  }
}

TEST_CASE("a shard file cut short or altered anywhere is refused") {
  const SweepSpec spec = parse_sweep_spec(kSpec, "g.ini");
  const std::string file = format_shard(make_shard(spec, {1, 3}), fnv1a);
  CHECK(parse_shard_file(file, fnv1a).indices == std::vector<std::uint64_t>{1, 4, 7, 10});
  for (std::size_t n = 0; n < file.size(); ++n)
    CHECK_THROWS(parse_shard_file(file.substr(0, n), fnv1a));
  const auto rows_start = file.find("\n1,") + 1;
  for (std::size_t at = rows_start; at < file.rfind("# end"); ++at) {
    std::string altered = file;
    altered[at] = altered[at] == '7' ? '8' : '7';
    if (altered == file) continue;
    CHECK_THROWS(parse_shard_file(altered, fnv1a));
  }
  // Another spec: same N, another hash.
  std::string other = kSpec;
  other.replace(other.find("0.25"), 4, "0.3");
  const SweepSpec spec2 = parse_sweep_spec(other, "o.ini");
  std::vector<Shard> mixed = {make_shard(spec, {0, 2}), make_shard(spec2, {1, 2})};
  CHECK_THROWS_WITH(merge_shards(mixed, {"a", "b"}), Catch::StartsWith("b: a shard of another spec"));
  // Another srse: the same spec, the same N, results that need not be the same.
  std::vector<Shard> versions = {make_shard(spec, {0, 2}), make_shard(spec, {1, 2})};
  versions[1].version = "0.2.0";
  CHECK_THROWS_WITH(merge_shards(versions, {"a", "b"}), Catch::StartsWith("b: written by srse 0.2.0, but a by srse 0.1.0"));
}
