// Helpers for tests of saved states: a state's round trip through the payload, and a state
// changed between reading its fields and checking them (what a crafted file could hold).
#pragma once

#include <sstream>
#include <string>
#include <type_traits>

#include "io/payload_codec.hpp"

namespace srse::test {

/// `value` encoded and decoded again (checked as it is read).
template <class T>
T round_trip(const T& value) {
  return payload::decode<T>(payload::encode(value), "test");
}

/// The fields of `good`, read back into a fresh T with the field `name` (of loading type F)
/// passed to change(F&) once read, and then checked as the loader checks them (loaded()).
/// Throws what the check throws: std::invalid_argument for an inconsistent state.
template <class F, class T, class Change>
T tampered(const T& good, const std::string& name, Change change) {
  const std::string bytes = payload::encode(good);
  std::istringstream in(bytes, std::ios::binary);
  CheckedInputArchive ar(in, bytes.size());
  std::uint32_t version = 0;
  ar(version);  // the top class's version, which Cereal writes before its fields
  T out;
  state_archive::FieldLoader<CheckedInputArchive> loader{ar, version};
  bool found = false;
  for_each_saved_field(out, [&](const char* field, auto& f, auto since) {
    loader(field, f, since);
    if (field != name) return;
    auto& target = [&f]() -> auto& {
      if constexpr (IsSaved<std::remove_cvref_t<decltype(f)>>::value) return f.into;
      else return f;
    }();
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(target)>, F>) {
      change(target);
      found = true;
    }
  });
  if (!found) throw std::logic_error("tampered: no field " + name + " of that type");
  loaded(out);
  return out;
}

}  // namespace srse::test
