// cli/state_json.hpp — any value with a field list (core/fields.hpp) as JSON, in saved order:
// structs as objects, containers and sequences as arrays, pairs as two-element arrays. srse
// inspect --json shows the saved state with it, so every field of a list shows with no more code.
#pragma once

#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "core/fields.hpp"

namespace srse::cli {

template <class T>
nlohmann::ordered_json state_json(const T& x) {
  using nlohmann::ordered_json;
  if constexpr (std::is_enum_v<T>) {
    return static_cast<std::underlying_type_t<T>>(x);
  } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
    return x;
  } else if constexpr (IsVector<T>::value || IsArray<T>::value) {
    ordered_json a = ordered_json::array();
    for (const auto& e : x) a.push_back(state_json(e));
    return a;
  } else if constexpr (IsSequence<T>::value) {
    ordered_json a = ordered_json::array();
    x.each([&a](const auto& e) { a.push_back(state_json(e)); });
    return a;
  } else if constexpr (IsSaved<T>::value) {
    return state_json(x.view);
  } else if constexpr (IsPair<T>::value) {
    return ordered_json::array({state_json(x.first), state_json(x.second)});
  } else {
    ordered_json o = ordered_json::object();
    for_each_saved_field(x, [&o](const char* name, const auto& f, auto) { o[name] = state_json(f); });
    return o;
  }
}

}  // namespace srse::cli
