// srse/params.hpp — a world's parameters, declared once (srse-plugin(7), PARAMETERS).
// Header-only; it needs nothing but the C++ standard library and the other SDK headers.
//
// A plugin declares each parameter it accepts — name, type, the choices or the range, the
// default, one line of help, and whether it is a --param, a world-file header key, or both —
// in one ParamSpec. The spec then reads the world file's header lines and WorldConfig::params
// with the standard messages (an unknown key, a key given twice, a bad value), the host lists it
// (`srse worlds --params NAME`) and `srse check-plugin` tries every declared choice.
//
//   const srse::ParamSpec& parameters() {
//     static const srse::ParamSpec spec("corridor", {
//         srse::integer_param("length", 2, 1000, "", "the corridor's cells", srse::ParamInfo::kHeader),
//         srse::on_off_param("slip", "off", "a move fails one time in four")});
//     return spec;
//   }
//   SRSE_WORLD_PARAMETERS(parameters)       // once, beside SRSE_WORLD_PLUGIN
//
//   srse::ParamValues values = parameters().defaults();
//   while (const srse::HeaderLine* h = reader.next_header()) parameters().read_header(values, *h, reader);
//   parameters().read_params(values, config.params);   // throws WorldError "corridor: ..."
//   const bool slip = values.on("slip");
//
// ParamInfo and ParamSpec are read by the host from the plugin's memory: their layout is part of
// the ABI and never changes (a new layout would be a new symbol, srse-plugin(7) COMPATIBILITY).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <srse/world.hpp>
#include <srse/world_file.hpp>

namespace srse {

/// One parameter of a world.
struct ParamInfo {
  enum class Type : std::uint8_t { kChoice, kInteger, kReal, kText };
  /// Where it may be given: as --param KEY=VALUE (WorldConfig::params), as a `KEY: VALUE` line
  /// of the world file's header, or both (the --param wins).
  enum Where : std::uint8_t { kParam = 1, kHeader = 2, kBoth = 3 };

  std::string name;                  ///< [A-Za-z0-9_-]+, unique in the spec
  Type type = Type::kText;
  std::vector<std::string> choices;  ///< kChoice: the values, in the order messages list them
  double min = 0, max = 0;           ///< kInteger, kReal: the closed range of values
  std::string unit;                  ///< kInteger, kReal: shown after the range ("m"); may be empty
  std::string default_value;         ///< the value when not given; "" when the world derives it
                                     ///< (from other values or the file; the help says how)
  std::string help;                  ///< one line: what it does
  std::uint8_t where = kParam;       ///< Where, or'ed
};

/// A choice among fixed values (messages list them in this order).
inline ParamInfo choice_param(std::string name, std::vector<std::string> choices,
                              std::string default_value, std::string help,
                              std::uint8_t where = ParamInfo::kParam) {
  ParamInfo p;
  p.name = std::move(name), p.type = ParamInfo::Type::kChoice, p.choices = std::move(choices);
  p.default_value = std::move(default_value), p.help = std::move(help), p.where = where;
  return p;
}
/// on or off.
inline ParamInfo on_off_param(std::string name, std::string default_value, std::string help,
                              std::uint8_t where = ParamInfo::kParam) {
  return choice_param(std::move(name), {"on", "off"}, std::move(default_value), std::move(help), where);
}
/// A whole number in [min, max].
inline ParamInfo integer_param(std::string name, std::int64_t min, std::int64_t max,
                               std::string default_value, std::string help,
                               std::uint8_t where = ParamInfo::kParam) {
  ParamInfo p;
  p.name = std::move(name), p.type = ParamInfo::Type::kInteger;
  p.min = static_cast<double>(min), p.max = static_cast<double>(max);
  p.default_value = std::move(default_value), p.help = std::move(help), p.where = where;
  return p;
}
/// A finite real number in [min, max], in `unit` (may be empty).
inline ParamInfo real_param(std::string name, double min, double max, std::string unit,
                            std::string default_value, std::string help,
                            std::uint8_t where = ParamInfo::kParam) {
  ParamInfo p;
  p.name = std::move(name), p.type = ParamInfo::Type::kReal, p.min = min, p.max = max;
  p.unit = std::move(unit), p.default_value = std::move(default_value), p.help = std::move(help);
  p.where = where;
  return p;
}
/// Any text; the world checks it.
inline ParamInfo text_param(std::string name, std::string default_value, std::string help,
                            std::uint8_t where = ParamInfo::kParam) {
  ParamInfo p;
  p.name = std::move(name), p.type = ParamInfo::Type::kText;
  p.default_value = std::move(default_value), p.help = std::move(help), p.where = where;
  return p;
}

namespace params {

/// A number for a message: whole numbers exactly, others as %g.
inline std::string number_text(double v) {
  char buf[40];
  if (std::fabs(v) < 1e15 && v == std::floor(v)) std::snprintf(buf, sizeof buf, "%.0f", v);
  else std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// "[min, max]" and the unit, for a message.
inline std::string range_text(const ParamInfo& p) {
  return "[" + number_text(p.min) + ", " + number_text(p.max) + "]" + (p.unit.empty() ? "" : " " + p.unit);
}

/// "a, b or c", each item wrapped in `quote`.
inline std::string or_list(const std::vector<std::string>& items, const char* quote = "") {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i)
    s += (i == 0 ? "" : i + 1 == items.size() ? " or " : ", ") + std::string(quote) + items[i] + quote;
  return s;
}

/// `text` as the whole number it spells exactly, or false.
inline bool parse_integer(std::string_view text, std::int64_t& out) {
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, out);
  return !text.empty() && ec == std::errc{} && p == end;
}

/// `text` as the finite number it spells exactly, or false.
inline bool parse_real(std::string_view text, double& out) {
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, out);
  return !text.empty() && ec == std::errc{} && p == end && std::isfinite(out);
}

/// Why `value` is not a value of `p` as a --param, or "": "'x' is not walls or none", "'x' is
/// not a number", "0.1 is outside [0, 0.05] m".
inline std::string value_problem(const ParamInfo& p, std::string_view value) {
  const std::string v(value);
  switch (p.type) {
    case ParamInfo::Type::kChoice:
      for (const auto& c : p.choices)
        if (c == value) return "";
      return "'" + v + "' is not " + or_list(p.choices);
    case ParamInfo::Type::kInteger: {
      std::int64_t n = 0;
      if (!parse_integer(value, n)) return "'" + v + "' is not a whole number";
      if (static_cast<double>(n) < p.min || static_cast<double>(n) > p.max) return v + " is outside " + range_text(p);
      return "";
    }
    case ParamInfo::Type::kReal: {
      double x = 0;
      if (!parse_real(value, x)) return "'" + v + "' is not a number";
      if (x < p.min || x > p.max) return v + " is outside " + range_text(p);
      return "";
    }
    case ParamInfo::Type::kText: return "";
  }
  return "";
}

/// Why `value` is not a value of `p` on a header line (at the value), or "": "mask must be
/// 'walls' or 'none', not 'x'", "stem must be a whole number from 0 to 32, not 'x'".
inline std::string header_problem(const ParamInfo& p, std::string_view value) {
  if (value_problem(p, value).empty()) return "";
  const std::string tail = ", not '" + std::string(value) + "'";
  switch (p.type) {
    case ParamInfo::Type::kChoice: return p.name + " must be " + or_list(p.choices, "'") + tail;
    case ParamInfo::Type::kInteger:
      return p.name + " must be a whole number from " + number_text(p.min) + " to " + number_text(p.max) + tail;
    case ParamInfo::Type::kReal:
      return p.name + " must be a number from " + number_text(p.min) + " to " + number_text(p.max) +
             (p.unit.empty() ? "" : " " + p.unit) + tail;
    case ParamInfo::Type::kText: break;
  }
  return "";
}

}  // namespace params

/// The values of a world's parameters, as ParamSpec read them.
class ParamValues {
 public:
  enum class From : std::uint8_t { kDefault, kHeader, kParam };

  /// The value in force: the --param's, else the world file's header line's, else the default
  /// ("" for a default the world derives). Throws std::logic_error for an undeclared name.
  const std::string& text(std::string_view name) const { return entry(name).value; }
  From from(std::string_view name) const { return entry(name).from; }
  /// Whether a --param or a header line gave it.
  bool given(std::string_view name) const { return from(name) != From::kDefault; }
  bool on(std::string_view name) const { return text(name) == "on"; }
  /// The index of the value among a kChoice parameter's choices.
  std::size_t choice(std::string_view name) const {
    const Entry& e = entry(name);
    for (std::size_t i = 0; i < e.info->choices.size(); ++i)
      if (e.info->choices[i] == e.value) return i;
    throw std::logic_error("parameter " + e.info->name + " has no choice '" + e.value + "'");
  }
  std::int64_t integer(std::string_view name) const {
    std::int64_t n = 0;
    if (!params::parse_integer(text(name), n)) throw std::logic_error("parameter " + std::string(name) + " is not set");
    return n;
  }
  double real(std::string_view name) const {
    double x = 0;
    if (!params::parse_real(text(name), x)) throw std::logic_error("parameter " + std::string(name) + " is not set");
    return x;
  }

 private:
  friend class ParamSpec;
  struct Entry {
    const ParamInfo* info;
    std::string value;
    From from;
  };
  const Entry& entry(std::string_view name) const {
    for (const Entry& e : entries_)
      if (e.info->name == name) return e;
    throw std::logic_error("no parameter '" + std::string(name) + "' is declared");
  }
  std::vector<Entry> entries_;
};

/// Every parameter of a plugin, and how to read them.
class ParamSpec {
 public:
  /// `plugin` prefixes the messages ("grid-maze: unknown parameter 'x'").
  ParamSpec(std::string plugin, std::vector<ParamInfo> params)
      : plugin_(std::move(plugin)), params_(std::move(params)) {}

  const std::string& plugin() const { return plugin_; }
  const std::vector<ParamInfo>& params() const { return params_; }
  const ParamInfo* find(std::string_view name) const {
    for (const auto& p : params_)
      if (p.name == name) return &p;
    return nullptr;
  }
  /// The keys a world file's header may carry for these parameters, in declaration order.
  std::vector<std::string> header_keys() const {
    std::vector<std::string> keys;
    for (const auto& p : params_)
      if (p.where & ParamInfo::kHeader) keys.push_back(p.name);
    return keys;
  }

  /// Every parameter at its default.
  ParamValues defaults() const {
    ParamValues v;
    for (const auto& p : params_) v.entries_.push_back({&p, p.default_value, ParamValues::From::kDefault});
    return v;
  }

  /// If `h` is a header parameter, checks its value (a bad one throws WorldFileError at the
  /// value: "mask must be 'walls' or 'none', not 'x'") and sets it; returns whether it was one.
  /// The reader has refused a repeated key already.
  bool read_header(ParamValues& values, const HeaderLine& h, const WorldFileReader& reader) const {
    const ParamInfo* p = find(h.key);
    if (p == nullptr || !(p->where & ParamInfo::kHeader)) return false;
    if (const std::string why = params::header_problem(*p, h.value); !why.empty()) reader.fail_value(h, why);
    set(values, *p, h.value, ParamValues::From::kHeader);
    return true;
  }

  /// Reads WorldConfig::params over `values`: throws WorldError "PLUGIN: unknown parameter
  /// 'KEY'", "PLUGIN: parameter 'KEY' given twice" or "PLUGIN: parameter KEY: 'x' is not walls or
  /// none", in the order the pairs come.
  void read_params(ParamValues& values, const std::vector<std::pair<std::string, std::string>>& given) const {
    for (std::size_t i = 0; i < given.size(); ++i) {
      const auto& [key, value] = given[i];
      const ParamInfo* p = find(key);
      if (p == nullptr || !(p->where & ParamInfo::kParam)) fail("unknown parameter '" + key + "'");
      for (std::size_t j = 0; j < i; ++j)
        if (given[j].first == key) fail("parameter '" + key + "' given twice");
      if (const std::string why = params::value_problem(*p, value); !why.empty())
        fail("parameter " + key + ": " + why);
      set(values, *p, value, ParamValues::From::kParam);
    }
  }
  /// defaults(), then read_params().
  ParamValues parse(const std::vector<std::pair<std::string, std::string>>& given) const {
    ParamValues v = defaults();
    read_params(v, given);
    return v;
  }

  /// Throws WorldError "PLUGIN: why".
  [[noreturn]] void fail(const std::string& why) const { throw WorldError(plugin_ + ": " + why); }

  /// Why the declaration itself is wrong, or "": a name empty, not of [A-Za-z0-9_-] or given
  /// twice; no help; a choice parameter without choices or with one twice; a range with
  /// min > max or not finite; a default that is not a value of its parameter; a parameter that
  /// is neither a --param nor a header key. `srse check-plugin` and `srse worlds --params` check it.
  std::string problem() const {
    for (std::size_t i = 0; i < params_.size(); ++i) {
      const ParamInfo& p = params_[i];
      const std::string who = "parameter '" + p.name + "'";
      if (p.name.empty()) return "a parameter has no name";
      for (const char c : p.name)
        if (!world_file::is_key_char(c)) return who + ": a name is made of [A-Za-z0-9_-]";
      for (std::size_t j = 0; j < i; ++j)
        if (params_[j].name == p.name) return who + " is declared twice";
      if (p.help.empty()) return who + " has no help";
      if ((p.where & ParamInfo::kBoth) == 0 || (p.where & ~ParamInfo::kBoth) != 0)
        return who + " is neither a --param nor a header key";
      if (p.type == ParamInfo::Type::kChoice) {
        if (p.choices.empty()) return who + " has no choices";
        for (std::size_t a = 0; a < p.choices.size(); ++a)
          for (std::size_t b = 0; b < a; ++b)
            if (p.choices[a] == p.choices[b]) return who + " lists the choice '" + p.choices[a] + "' twice";
      }
      if ((p.type == ParamInfo::Type::kInteger || p.type == ParamInfo::Type::kReal) &&
          !(std::isfinite(p.min) && std::isfinite(p.max) && p.min <= p.max))
        return who + " has the range " + params::range_text(p);
      if (!p.default_value.empty())
        if (const std::string why = params::value_problem(p, p.default_value); !why.empty())
          return who + ": its default " + why;
    }
    return "";
  }

 private:
  static void set(ParamValues& values, const ParamInfo& p, std::string_view value, ParamValues::From from) {
    for (auto& e : values.entries_)
      if (e.info == &p) e.value = std::string(value), e.from = from;
  }

  std::string plugin_;
  std::vector<ParamInfo> params_;
};

/// The type of the function SRSE_WORLD_PARAMETERS exports.
using ParamsFunction = const ParamSpec&();

}  // namespace srse

/// Exports the plugin's parameters (the optional ABI symbol srse_world_parameters, srse-plugin(7)
/// EXPORTED SYMBOLS): `spec` is a function `const srse::ParamSpec& spec()` at namespace scope,
/// which returns the same object on every call (a function-local static). Use it once, at global
/// scope, beside SRSE_WORLD_PLUGIN.
#define SRSE_WORLD_PARAMETERS(spec) \
  extern "C" SRSE_WORLD_EXPORT ::srse::ParamsFunction* const srse_world_parameters = &(spec);
