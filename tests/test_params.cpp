// The parameter table (core/params.hpp) is the one definition of each model parameter: the
// defaults of Params, Params::validate, the field list, the command line's options and their
// --help, srse-model(7)'s PARAMETERS entries and the defaults srse-run(1) and
// srse-experiment(1) state all come from it or are compared with it here.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli/params_manual.hpp"
#include "core/params.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string squeezed(const std::string& text) {
  return std::regex_replace(text, std::regex("\\s+"), " ");
}

// Params with `row`'s field set to x (a number), from a base whose other fields are in range
// and where no other field's check depends on this one.
template <class T>
std::string validate_with(const Param<T>& row, double x) {
  Params p;
  p.differentiation = false;  // (the depth's check reads the trace length while it is on)
  p.*row.member = static_cast<T>(x);
  return p.validate();
}

// An option's name as a regex for its roff form ("\-\-trace\-length").
std::string roff_option_regex(const std::string& option) {
  std::string out;
  for (char c : option) out += c == '-' ? std::string("\\\\-") : std::string(1, c);
  return out;
}

// The option's entry in a command page: from the `.B[IR] \-\-name` line that follows a .TP to
// the next paragraph, roff removed.
std::string page_entry(const std::string& page, const std::string& option) {
  const std::string escaped = roff_option_regex(option);
  std::smatch m;
  if (!std::regex_search(page, m, std::regex("\n\\.TP\n\\.B[IR]? \\\\-\\\\-" + escaped + "( [^\n]*)?\n")))
    return {};
  const std::size_t start = m.position(0) + 4;
  std::size_t end = page.size();
  for (const char* next : {"\n.TP", "\n.SS", "\n.SH", "\n.PP"})
    end = std::min(end, page.find(next, start + 1));
  std::string text = page.substr(start, end - start);
  text = std::regex_replace(text, std::regex("(^|\n)\\.[A-Z]+ ?"), " ");
  text = std::regex_replace(text, std::regex("\\\\f[BIRP]"), "");
  text = std::regex_replace(text, std::regex("\\\\-"), "-");
  text = std::regex_replace(text, std::regex("\""), "");
  return squeezed(text);
}

}  // namespace

TEST_CASE("the table gives Params its defaults and its field list") {
  const Params p;
  std::vector<std::string> names;
  std::vector<std::string> rows_in_saved_order[5];
  for_each_param([&](const auto& row) {
    INFO(row.name);
    CHECK((p.*row.member == row.fallback));
    REQUIRE(row.since >= 1);
    REQUIRE(row.since <= 4);
    rows_in_saved_order[row.since].push_back(row.name);
    names.push_back(row.name);
  });
  REQUIRE(names.size() > 1);
  // The field list: every row, a later version's after the earlier's.
  std::vector<std::string> listed, expected;
  for_each_saved_field(p, [&](const char* name, const auto&, auto) { listed.emplace_back(name); });
  for (const auto& version : rows_in_saved_order) expected.insert(expected.end(), version.begin(), version.end());
  CHECK(listed == expected);
  // The model's defaults are the command line's: hypothesis management on.
  CHECK(p.differentiation);
  CHECK(p.validate().empty());
}

TEST_CASE("Params::validate checks each row's range, with the row's option in its message") {
  std::size_t ranged = 0;
  for_each_param([&](const auto& row) {
    using T = std::remove_cvref_t<decltype(row.fallback)>;
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const ParamRange& r = row.range;
      if (r.kind == ParamRange::Kind::kNone) return;
      ++ranged;
      INFO(row.name);
      const std::string bad = row.option_name() + ": " + r.requirement(std::is_integral_v<T>);
      CHECK(validate_with(row, static_cast<double>(row.fallback)) == "");
      const double step = std::is_integral_v<T> ? 1.0 : 0.0;
      const auto below = [&](double x) { return step > 0 ? x - step : std::nextafter(x, -INFINITY); };
      const auto over = [&](double x) { return step > 0 ? x + step : std::nextafter(x, INFINITY); };
      if (r.kind == ParamRange::Kind::kInterval) {
        CHECK(validate_with(row, r.high) == "");
        CHECK(validate_with(row, over(r.high)) == bad);
        if (r.above) CHECK(validate_with(row, r.low) == bad);
        else CHECK(validate_with(row, r.low) == "");
        if (!(std::is_unsigned_v<T> && r.low == 0) && !r.above) CHECK(validate_with(row, below(r.low)) == bad);
      } else if (r.kind == ParamRange::Kind::kAtLeast) {
        CHECK(validate_with(row, r.low) == "");
        if (!(std::is_unsigned_v<T> && r.low == 0)) CHECK(validate_with(row, below(r.low)) == bad);
      } else {
        CHECK(validate_with(row, 1e300) == "");
      }
      if constexpr (std::is_floating_point_v<T>) {
        CHECK(validate_with(row, std::numeric_limits<double>::infinity()) == bad);
        CHECK(validate_with(row, std::nan("")) == bad);
      }
    }
  });
  CHECK(ranged > 1);
  // The two rows whose range reads other fields.
  Params p;
  p.creation_delays.clear();
  CHECK(p.validate() == "creation-delays: at least one delay is needed");
  p.creation_delays = {1, 9};
  CHECK(p.validate() == "creation-delays: each delay must be in 1..trace-length");
  p.creation_delays = {2, 2};
  CHECK(p.validate() == "creation-delays: a delay is given twice");
  p = Params{};
  p.differentiation_depth = 0;
  CHECK(p.validate() == "differentiation-depth: must be at least 1");
  p.differentiation_depth = 7;
  p.creation_delays = {1, 2};
  CHECK(p.validate() ==
        "differentiation-depth: 7 steps before a creation delay of 2 need trace-length 9 or more (give "
        "--trace-length, a smaller --differentiation-depth, or --differentiation off)");
  p.differentiation = false;
  CHECK(p.validate().empty());
}

TEST_CASE("--help gives each option of the table with its default and its help") {
  const std::string help = test::srse_output("run --help");
  const std::string model = help.substr(help.find("Model options (srse-model(7)):"));
  std::size_t options = 0;
  for_each_param([&](const auto& row) {
    if (row.kind == OptionKind::kNone) return;
    ++options;
    const std::string name = row.option_name();
    INFO(name);
    std::smatch m;
    REQUIRE(std::regex_search(model, m, std::regex("\n  --" + name + "( arg)?( \\(=([^)]*)\\))?( +)")));
    const bool has_arg = m[1].matched;
    CHECK(has_arg == (row.kind != OptionKind::kFlag));
    if (row.kind == OptionKind::kValue || row.kind == OptionKind::kOnOff || row.kind == OptionKind::kChoice) {
      REQUIRE(m[3].matched);
      CHECK(m[3].str() == param_default_text(row));
    } else {
      CHECK_FALSE(m[3].matched);  // a flag, or an option that turns another field on
    }
    // The help follows, wrapped over as many lines as it takes.
    const std::string rest = squeezed(model.substr(m.position(0) + m.length(0), 400));
    CHECK(rest.rfind(squeezed(row.help), 0) == 0);
  });
  // And nothing else is a model option.
  const std::regex option_line("\n  --");
  CHECK(static_cast<std::size_t>(std::distance(std::sregex_iterator(model.begin(), model.end(), option_line),
                                               std::sregex_iterator())) == options);
}

TEST_CASE("srse-model(7)'s PARAMETERS entries are the table's") {
  const std::string page = read_text(test::source_dir() / "man" / "srse-model.7");
  REQUIRE(page.find(cli::kParametersBegin) != std::string::npos);
  const std::string expected = cli::with_parameters(page);
  INFO("run `ninja -C build update-man-parameters`; the entries should be:\n" << cli::parameters_roff());
  CHECK(expected == page);
  for_each_param([&](const auto& row) { CHECK(page.find(".BR " + std::string(row.name) + " \" (") != std::string::npos); });
}

TEST_CASE("srse-run(1) and srse-experiment(1) state each option's default as the table does") {
  for (const char* name : {"srse-run.1", "srse-experiment.1"}) {
    const std::string page = read_text(test::source_dir() / "man" / name);
    for_each_param([&](const auto& row) {
      if (row.kind != OptionKind::kValue && row.kind != OptionKind::kOnOff && row.kind != OptionKind::kChoice)
        return;
      INFO(name << " --" << row.option_name());
      const std::string entry = page_entry(page, row.option_name());
      REQUIRE_FALSE(entry.empty());
      INFO(entry);
      CHECK(entry.find("default " + param_default_text(row)) != std::string::npos);
    });
  }
}
