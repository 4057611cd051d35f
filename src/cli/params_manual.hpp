// cli/params_manual.hpp — srse-model(7)'s PARAMETERS entries, from the parameter table
// (core/params.hpp): each parameter's name, option, default, range and description. The page
// holds them between two marker lines; tests/test_params.cpp fails when they differ from what
// the table gives, and `ninja -C build update-man-parameters` writes them (tools:
// src/cli/update_man_parameters.cpp).
#pragma once

#include <string>
#include <string_view>

#include "core/params.hpp"

namespace srse::cli {

inline constexpr std::string_view kParametersBegin =
    ".\\\" The entries below are generated from the table in src/core/params.hpp";
inline constexpr std::string_view kParametersEnd = ".\\\" End of the generated entries.";

/// Text for roff: '-' as \-, so that an option is not hyphenated.
inline std::string roff_escaped(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '-') out += "\\-";
    else out += c;
  }
  return out;
}

/// The entries (.TP paragraphs), one per row, in table order.
inline std::string parameters_roff() {
  std::string out;
  for_each_param([&out](const auto& p) {
    const std::string option = "\\fB\\-\\-" + roff_escaped(p.option_name()) + "\\fP";
    std::string given;
    switch (p.kind) {
      case OptionKind::kValue:
      case OptionKind::kEnables:
      case OptionKind::kFlag: given = option; break;
      case OptionKind::kOnOff: given = "\\fB\\-\\-" + roff_escaped(p.option_name()) + " on\\fP|\\fBoff\\fP"; break;
      case OptionKind::kChoice: {
        const auto names = param_choices(p.choices);
        given = "\\fB\\-\\-" + roff_escaped(p.option_name()) + " " + roff_escaped(names[0]) + "\\fP";
        for (std::size_t i = 1; i < names.size(); ++i) given += "|\\fB" + roff_escaped(names[i]) + "\\fP";
        break;
      }
      case OptionKind::kNone: {
        // The option of the row that turns this one on, if any.
        for_each_param([&](const auto& other) {
          if constexpr (std::is_same_v<std::remove_cvref_t<decltype(p.fallback)>, bool>)
            if (other.kind == OptionKind::kEnables && other.enables == p.member)
              given = "on when \\fB\\-\\-" + roff_escaped(other.option_name()) + "\\fP is given";
        });
        if (given.empty()) given = "no option";
        break;
      }
    }
    if constexpr (IsVector<std::remove_cvref_t<decltype(p.fallback)>>::value) given += " \\fIt\\fP ...";
    std::string range = *p.range_text != '\0' ? p.range_text : p.range.text();
    out += ".TP\n.BR " + std::string(p.name) + " \" (" + given + ", default " + param_default_text(p) +
           (range.empty() ? "" : ", " + range) + ")\"\n";
    out += std::string(*p.doc != '\0' ? p.doc : p.help) + "\n";
  });
  return out;
}

/// `page` with its generated entries (between the markers) made from the table; the page as
/// it is when it has no markers.
inline std::string with_parameters(const std::string& page) {
  const auto begin = page.find(kParametersBegin);
  const auto end = page.find(kParametersEnd);
  if (begin == std::string::npos || end == std::string::npos || end < begin) return page;
  // The marker's comment lines stay; the entries follow them.
  auto first = page.find('\n', begin);
  while (first != std::string::npos && first < end && page.compare(first + 1, 3, ".\\\"") == 0 &&
         page.compare(first + 1, kParametersEnd.size(), kParametersEnd) != 0)
    first = page.find('\n', first + 1);
  if (first == std::string::npos || first > end) return page;
  return page.substr(0, first + 1) + parameters_roff() + page.substr(end);
}

}  // namespace srse::cli
