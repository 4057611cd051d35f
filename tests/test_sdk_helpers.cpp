// The SDK's helpers for world authors (srse-plugin(7), PARAMETERS, GRID FILES, SAVED STATE):
// srse/params.hpp's standard messages and checks, srse/grid_file.hpp's labels, moves and
// positions, and srse/saved_bytes.hpp's bounds. What the in-tree plugins make of them is their
// own tests' (plugins/NAME/tests/).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "srse/grid_file.hpp"
#include "srse/params.hpp"
#include "srse/saved_bytes.hpp"

using Catch::Matchers::Message;
using srse::ParamInfo;

namespace {

const srse::ParamSpec& spec() {
  static const srse::ParamSpec s("demo", {
      srse::choice_param("mode", {"fast", "slow", "off"}, "fast", "how it runs", ParamInfo::kBoth),
      srse::integer_param("size", 2, 40, "8", "the cells", ParamInfo::kHeader),
      srse::real_param("noise", 0, 0.5, "m", "0", "the sensors' noise"),
      srse::on_off_param("slip", "", "moves slip (default: the file's)"),
      srse::text_param("label", "x", "a name"),
  });
  return s;
}

// What read_params throws for `params`, or "".
std::string refusal(const std::vector<std::pair<std::string, std::string>>& params) {
  try {
    (void)spec().parse(params);
  } catch (const srse::WorldError& e) {
    return e.what();
  }
  return "";
}

// What reading a world file's header with the spec throws, or "".
std::string header_refusal(const std::string& text) {
  try {
    srse::ParamValues v = spec().defaults();
    std::vector<std::string> keys = {"name"};
    for (const auto& k : spec().header_keys()) keys.push_back(k);
    srse::WorldFileReader reader(text, "d.world", keys);
    while (const srse::HeaderLine* h = reader.next_header()) spec().read_header(v, *h, reader);
  } catch (const srse::WorldFileError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("params: the standard messages for --param") {
  CHECK(refusal({}).empty());
  CHECK(refusal({{"colour", "red"}}) == "demo: unknown parameter 'colour'");
  CHECK(refusal({{"size", "3"}}) == "demo: unknown parameter 'size'");  // a header key only
  CHECK(refusal({{"mode", "slow"}, {"mode", "off"}}) == "demo: parameter 'mode' given twice");
  CHECK(refusal({{"mode", "quick"}}) == "demo: parameter mode: 'quick' is not fast, slow or off");
  CHECK(refusal({{"slip", "yes"}}) == "demo: parameter slip: 'yes' is not on or off");
  CHECK(refusal({{"noise", "lots"}}) == "demo: parameter noise: 'lots' is not a number");
  CHECK(refusal({{"noise", "nan"}}) == "demo: parameter noise: 'nan' is not a number");
  CHECK(refusal({{"noise", "0.6"}}) == "demo: parameter noise: 0.6 is outside [0, 0.5] m");
  CHECK(refusal({{"noise", " 0.1"}}) == "demo: parameter noise: ' 0.1' is not a number");
  CHECK(refusal({{"label", ""}}).empty());  // text: the world checks it
  // The first problem in the given order is the one reported.
  CHECK(refusal({{"mode", "quick"}, {"colour", "red"}}) == "demo: parameter mode: 'quick' is not fast, slow or off");
}

TEST_CASE("params: header lines, with the value's position, and what a --param overrides") {
  CHECK(header_refusal("name: a\nsize: 3\nmode: slow\n").empty());
  CHECK(header_refusal("name: a\nsize:  41\n") == "d.world:2:8: size must be a whole number from 2 to 40, not '41'");
  CHECK(header_refusal("name: a\nsize: 2.5\n") == "d.world:2:7: size must be a whole number from 2 to 40, not '2.5'");
  CHECK(header_refusal("name: a\nmode: quick\n") == "d.world:2:7: mode must be 'fast', 'slow' or 'off', not 'quick'");
  CHECK(header_refusal("name: a\nnoise: 1\n") == "d.world:2:1: unknown header key 'noise' (allowed: name, mode, size)");

  srse::ParamValues v = spec().defaults();
  CHECK(v.text("mode") == "fast");
  CHECK(v.from("mode") == srse::ParamValues::From::kDefault);
  CHECK_FALSE(v.given("slip"));
  CHECK(v.text("slip").empty());  // a default the world derives
  srse::WorldFileReader reader("name: a\nmode: slow\nsize: 12\n", "d.world", {"name", "mode", "size"});
  while (const srse::HeaderLine* h = reader.next_header()) spec().read_header(v, *h, reader);
  CHECK(v.text("mode") == "slow");
  CHECK(v.from("mode") == srse::ParamValues::From::kHeader);
  CHECK(v.integer("size") == 12);
  spec().read_params(v, {{"mode", "off"}, {"noise", "0.25"}, {"slip", "on"}});
  CHECK(v.text("mode") == "off");  // the --param wins
  CHECK(v.from("mode") == srse::ParamValues::From::kParam);
  CHECK(v.choice("mode") == 2);
  CHECK(v.real("noise") == 0.25);
  CHECK(v.on("slip"));
  CHECK_THROWS_AS(v.text("colour"), std::logic_error);
}

TEST_CASE("params: a declaration's own mistakes are found") {
  CHECK(spec().problem().empty());
  const auto problem = [](std::vector<ParamInfo> ps) { return srse::ParamSpec("p", std::move(ps)).problem(); };
  CHECK(problem({srse::on_off_param("a", "", "h"), srse::on_off_param("a", "", "h")}) == "parameter 'a' is declared twice");
  CHECK(problem({srse::on_off_param("a b", "", "h")}) == "parameter 'a b': a name is made of [A-Za-z0-9_-]");
  CHECK(problem({srse::on_off_param("a", "", "")}) == "parameter 'a' has no help");
  CHECK(problem({srse::on_off_param("a", "maybe", "h")}) == "parameter 'a': its default 'maybe' is not on or off");
  CHECK(problem({srse::choice_param("a", {}, "", "h")}) == "parameter 'a' has no choices");
  CHECK(problem({srse::choice_param("a", {"x", "y", "x"}, "", "h")}) == "parameter 'a' lists the choice 'x' twice");
  CHECK(problem({srse::real_param("a", 2, 1, "", "", "h")}) == "parameter 'a' has the range [2, 1]");
  CHECK(problem({srse::integer_param("a", 0, 9, "10", "h")}) == "parameter 'a': its default 10 is outside [0, 9]");
  CHECK(problem({srse::text_param("a", "", "h", 0)}) == "parameter 'a' is neither a --param nor a header key");
}

namespace {

srse::GridFormat labelled() {
  srse::GridFormat f;
  f.plugins = {"detour", "grid-maze"};
  f.labels = "12";
  return f;
}

std::string grid_refusal(const std::string& text, const srse::GridFormat& format) {
  try {
    (void)srse::parse_grid_file(text, "g.maze", format);
  } catch (const srse::WorldError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("grid files: labels, the plugins a file may name, moves, positions") {
  const srse::GridFile g = srse::parse_grid_file("name: d\nplugin: grid-maze\n; c\n#####\n#S11#\n#2#G#\n#222#\n", "g.maze", labelled());
  CHECK(g.rows == 4);
  CHECK(g.at(1, 2) == '1');
  CHECK(g.is_open(1, 2));
  CHECK(g.at(9, 9) == '#');
  CHECK(g.open_cells.size() == 8);  // S, two 1s, four 2s, G
  CHECK(g.row_line == std::vector<int>{4, 5, 6, 7});
  CHECK_THROWS_MATCHES(g.fail(2, 3, "a block ends here"), srse::WorldError, Message("g.maze:6:4: a block ends here"));
  CHECK(grid_refusal("name: d\nS3G\n", labelled()) ==
        "g.maze:2:2: unexpected character '3' in the grid (expected '#', '.', 'S', 'G', '1' or '2')");
  CHECK(grid_refusal("name: d\nplugin: tmaze\nSG\n", labelled()) == "g.maze:2:9: plugin must be 'detour', not 'tmaze'");
  // Reachable by eight moves, not by four.
  srse::GridFormat eight = labelled();
  eight.moves = 8;
  CHECK(grid_refusal("name: d\nS#\n#G\n", labelled()) == "g.maze:3:2: end location is not reachable from the start");
  CHECK(grid_refusal("name: d\nS#\n#G\n", eight).empty());
  srse::GridFormat unchecked = labelled();
  unchecked.moves = 0;
  CHECK(grid_refusal("name: d\nS#\n#G\n", unchecked).empty());
  // Smaller limits.
  srse::GridFormat small = labelled();
  small.max_rows = 2, small.max_cols = 3;
  CHECK(grid_refusal("name: d\nS..G\n", small) == "g.maze:2:4: grid row is longer than 3 columns");
  CHECK(grid_refusal("name: d\nS\n.\nG\n", small) == "g.maze:4:1: grid has more than 2 rows");
  small.max_bytes = 10;
  CHECK(grid_refusal("name: d\nS.G\n", small) == "g.maze:1:1: file is larger than 10 bytes");
}

TEST_CASE("grid files: a header key is the plugin's, through a hook or its parameters") {
  srse::GridFormat f = labelled();
  f.keys = {"block"};
  std::vector<std::string> blocks;
  const auto hook = [&](const srse::HeaderLine& h, const srse::WorldFileReader& r) {
    if (h.value.empty()) r.fail_value(h, "a block names two cells");
    blocks.push_back(h.value);
  };
  (void)srse::parse_grid_file("name: d\nblock: 1,1 1,2\nSG\n", "g.maze", f, hook);
  CHECK(blocks == std::vector<std::string>{"1,1 1,2"});
  CHECK_THROWS_MATCHES(srse::parse_grid_file("name: d\nblock:\nSG\n", "g.maze", f, hook), srse::WorldError,
                       Message("g.maze:2:7: a block names two cells"));
  srse::ParamValues v = spec().defaults();
  const srse::GridFile g = srse::parse_grid_file("name: d\nmode: slow\nSG\n", "g.maze", labelled(), spec(), v);
  CHECK(v.text("mode") == "slow");
  CHECK(g.find("mode")->value == "slow");
  CHECK_THROWS_MATCHES(srse::parse_grid_file("name: d\nmode: x\nSG\n", "g.maze", labelled(), spec(), v), srse::WorldError,
                       Message("g.maze:2:7: mode must be 'fast', 'slow' or 'off', not 'x'"));
}

TEST_CASE("saved bytes: what is written reads back, and every cut-short state is refused") {
  const std::vector<std::uint8_t> bytes =
      srse::ByteWriter("TST1").u8(7).u32(0xdeadbeef).u64(1ull << 60).f64(-0.1).boolean(true).str("a:b").bytes();
  REQUIRE(bytes.size() == 4 + 1 + 4 + 8 + 8 + 1 + 8 + 3);
  CHECK(bytes[5] == 0xef);  // little-endian
  {
    srse::ByteReader in(bytes, "t: saved state");
    in.size(bytes.size());
    in.magic("TST1");
    CHECK(in.u8() == 7);
    CHECK(in.u32() == 0xdeadbeef);
    CHECK(in.u64() == 1ull << 60);
    const double d = in.f64();
    CHECK(std::memcmp(&d, "\x9a\x99\x99\x99\x99\x99\xb9\xbf", 8) == 0);  // the bit pattern of -0.1
    CHECK(in.boolean());
    CHECK(in.str() == "a:b");
    in.end();
  }
  // Every prefix is refused by the reads themselves, never read past.
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    srse::ByteReader in(cut, "t: saved state");
    CHECK_THROWS_AS((in.magic("TST1"), in.u8(), in.u32(), in.u64(), in.f64(), in.boolean(), in.str()), srse::WorldError);
  }
  srse::ByteReader in(bytes, "t: saved state");
  CHECK_THROWS_MATCHES(in.size(3), srse::WorldError, Message("t: saved state has 37 bytes, expected 3"));
  CHECK_THROWS_MATCHES(in.magic("XYZ1"), srse::WorldError, Message("t: saved state does not start with the magic 'XYZ1'"));
  CHECK_THROWS_MATCHES(in.end(), srse::WorldError, Message("t: saved state has 37 bytes more than its layout"));
  const std::vector<std::uint8_t> flag{2};
  srse::ByteReader f(flag, "t: saved state");
  CHECK_THROWS_MATCHES(f.boolean(), srse::WorldError, Message("t: saved state has a flag that is neither 0 nor 1"));
  const std::vector<std::uint8_t> huge = srse::ByteWriter().u64(~0ull).bytes();
  srse::ByteReader h(huge, "t: saved state");
  CHECK_THROWS_MATCHES(h.str(), srse::WorldError, Message("t: saved state is cut short (a string of 18446744073709551615 bytes, 0 left)"));
}
