// io/state_archive.hpp — Cereal serialisation of the model's and the run's state.
//
// Payloads are Cereal portable-binary archives, little-endian, of versioned classes
// (CEREAL_CLASS_VERSION; a version newer than this build knows is rejected). Every container
// is written as a u64 count followed by its elements and read back through load_count(), which
// caps the count against the bytes still unread: a hostile count inside a payload with a valid
// checksum cannot make the loader allocate more than a small multiple of the file's size.
#pragma once

#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <cereal/archives/portable_binary.hpp>
#include <cereal/cereal.hpp>

#include "run/animat.hpp"

namespace srse {

/// Bad content in a file; what() is "<what failed>: <why>" (the caller adds the file name).
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input archive for payloads: knows how many bytes are left, so counts can be capped.
class CheckedInputArchive : public cereal::PortableBinaryInputArchive {
 public:
  CheckedInputArchive(std::istream& in, std::uint64_t size)
      : cereal::PortableBinaryInputArchive(in, Options::LittleEndian()), in_(&in), size_(size) {}
  std::uint64_t bytes_left() const {
    const auto pos = in_->tellg();
    return pos < 0 || std::uint64_t(pos) > size_ ? 0 : size_ - std::uint64_t(pos);
  }

 private:
  std::istream* in_;
  std::uint64_t size_;
};

namespace state_archive {

constexpr std::uint32_t kVersion = 1;

template <class A>
void check_version(std::uint32_t version, const char* what) {
  if (version > kVersion)
    throw FormatError(std::string("payload: ") + what + " state version " +
                      std::to_string(version) + " is newer than this srse (reads " +
                      std::to_string(kVersion) + ")");
  if (version == 0) throw FormatError(std::string("payload: ") + what + " state version 0");
}

/// Reads a count and checks that `min_bytes_each` bytes per element are still unread.
template <class A>
std::uint64_t load_count(A& ar, std::uint64_t min_bytes_each) {
  std::uint64_t n = 0;
  ar(n);
  if (const auto* c = dynamic_cast<const CheckedInputArchive*>(&ar)) {
    const std::uint64_t left = c->bytes_left();
    if (min_bytes_each == 0) min_bytes_each = 1;
    if (n > left / min_bytes_each)
      throw FormatError("payload: a size field claims " + std::to_string(n) +
                        " elements but only " + std::to_string(left) + " bytes are left");
  }
  return n;
}

/// Booleans travel as one byte that must be 0 or 1: reading any other byte into a bool would be
/// undefined behaviour, so a corrupted flag is a FormatError instead.
struct Flag {
  bool* b;
  template <class A>
  void save(A& ar) const {
    const std::uint8_t v = *b ? 1 : 0;
    ar(v);
  }
  template <class A>
  void load(A& ar) {
    std::uint8_t v = 0;
    ar(v);
    if (v > 1) throw FormatError("payload: a flag byte is " + std::to_string(v) + ", not 0 or 1");
    *b = v == 1;
  }
};
inline Flag flag(bool& b) { return Flag{&b}; }
inline Flag flag(const bool& b) { return Flag{const_cast<bool*>(&b)}; }

template <class A, class T>
void save_vector(A& ar, const std::vector<T>& v) {
  ar(std::uint64_t(v.size()));
  for (const T& x : v) ar(x);
}
template <class A, class T>
void load_vector(A& ar, std::vector<T>& v, std::uint64_t min_bytes_each) {
  const std::uint64_t n = load_count(ar, min_bytes_each);
  v.clear();
  v.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    T x{};
    ar(x);
    v.push_back(std::move(x));
  }
}
// std::vector<bool>-free byte vectors and strings are read in one go.
template <class A>
void save_bytes(A& ar, const std::string& s) {
  ar(std::uint64_t(s.size()));
  ar(cereal::binary_data(s.data(), s.size()));
}
template <class A>
void load_bytes(A& ar, std::string& s) {
  const std::uint64_t n = load_count(ar, 1);
  s.resize(n);
  ar(cereal::binary_data(s.data(), n));
}
template <class A>
void save_bytes(A& ar, const std::vector<std::uint8_t>& s) {
  ar(std::uint64_t(s.size()));
  ar(cereal::binary_data(s.data(), s.size()));
}
template <class A>
void load_bytes(A& ar, std::vector<std::uint8_t>& s) {
  const std::uint64_t n = load_count(ar, 1);
  s.resize(n);
  ar(cereal::binary_data(s.data(), n));
}

}  // namespace state_archive

// --- the state structs ---------------------------------------------------------------------
// Every struct with a field list (core/fields.hpp) is a versioned Cereal class whose fields are
// written in list order: numbers as themselves, bools as flag bytes, strings, vectors and
// arrays with a u64 count (arrays without), pairs as their two halves, nested structs as
// classes. Loading walks the same list, capping every count by the smallest size an element can
// have in the archive.

namespace state_archive {

/// The fewest bytes a value of type T takes in a payload (a nested class's version number,
/// written once per archive, is not counted).
template <class T>
constexpr std::uint64_t min_bytes() {
  if constexpr (std::is_same_v<T, bool>) return 1;
  else if constexpr (std::is_enum_v<T> || std::is_arithmetic_v<T>) return sizeof(T);
  else if constexpr (std::is_same_v<T, std::string> || IsVector<T>::value) return 8;
  else if constexpr (IsArray<T>::value) return std::tuple_size_v<T> * min_bytes<typename T::value_type>();
  else if constexpr (IsPair<T>::value)
    return min_bytes<typename T::first_type>() + min_bytes<typename T::second_type>();
  else {
    std::uint64_t n = 0;
    T probe{};
    for_each_saved_field(probe, [&n](const char*, auto& f, auto) {
      n += min_bytes<std::remove_cvref_t<decltype(f)>>();
    });
    return n;
  }
}

// The payload's sink for write_value (core/fields.hpp): the same order as the state hash.
template <class A>
struct FieldSaver {
  A& ar;
  template <class N>
  void number(N x) { ar(x); }
  void boolean(bool b) { ar(flag(b)); }
  void string(const std::string& s) { save_bytes(ar, s); }
  void size(std::size_t n) { ar(std::uint64_t(n)); }
  template <class T>
  void nested(const T& x) { ar(x); }  // a versioned class: its version, then its fields
};

// Loads the fields a class of version `version` has: one that first appears in a later version
// takes its before value (core/fields.hpp).
template <class A>
struct FieldLoader {
  A& ar;
  std::uint32_t version;
  template <class T, class S>
  void operator()(const char*, T& x, const S& since) {
    if (since.version <= version) get(x);
    else take_before(x, since);
  }
  template <class T, class S>
  static void take_before(T& x, const S& since) {
    if constexpr (IsSaved<T>::value) {
      into(x.into, [](auto& v) { v = {}; });
    } else if (since.before != nullptr) {
      x = *since.before;
    } else {
      x = T{};
    }
  }
  // A Saved field's loaded value goes to its member, or through its setter.
  template <class I, class Fill>
  static void into(I& target, Fill fill) {
    if constexpr (IsSetter<I>::value) {
      typename I::value_type v{};
      fill(v);
      target.fn(std::move(v));
    } else {
      fill(target);
    }
  }
  template <class T>
  void get(T& x) {
    if constexpr (std::is_same_v<T, bool>) {
      ar(flag(x));
    } else if constexpr (std::is_enum_v<T>) {
      std::underlying_type_t<T> raw{};
      ar(raw);
      x = static_cast<T>(raw);
    } else if constexpr (std::is_same_v<T, std::string>) {
      load_bytes(ar, x);
    } else if constexpr (IsVector<T>::value) {
      const std::uint64_t n = load_count(ar, min_bytes<typename T::value_type>());
      x.clear();
      x.reserve(n);
      for (std::uint64_t i = 0; i < n; ++i) {
        typename T::value_type e{};
        get(e);
        x.push_back(std::move(e));
      }
    } else if constexpr (IsSaved<T>::value) {
      into(x.into, [this](auto& v) { get(v); });
    } else if constexpr (IsArray<T>::value) {
      for (auto& e : x) get(e);
    } else if constexpr (IsPair<T>::value) {
      get(x.first);
      get(x.second);
    } else {
      ar(x);
    }
  }
};

}  // namespace state_archive

template <class A, HasFields T>
void save(A& ar, const T& value, std::uint32_t) {
  state_archive::FieldSaver<A> sink{ar};
  write_fields(sink, value);
}
template <class A, HasFields T>
void load(A& ar, T& value, std::uint32_t version) {
  const char* what = field_list_label(static_cast<const T*>(nullptr));
  const std::uint32_t current = cereal::detail::Version<T>::version;
  if (version > current)
    throw FormatError(std::string("payload: ") + what + " state version " + std::to_string(version) +
                      " is newer than this srse (reads " + std::to_string(current) + ")");
  if (version == 0) throw FormatError(std::string("payload: ") + what + " state version 0");
  // A value a field cannot hold (a setter's refusal) or fields that do not fit together
  // (loaded()) are bad content, like a malformed archive.
  try {
    for_each_saved_field(value, state_archive::FieldLoader<A>{ar, version});
    if constexpr (ChecksLoaded<T>) loaded(value);
  } catch (const std::invalid_argument& e) {
    throw FormatError(std::string("payload: ") + e.what());
  }
}

}  // namespace srse

CEREAL_CLASS_VERSION(srse::Params, 4)
CEREAL_CLASS_VERSION(srse::Hypothesis, 1)
CEREAL_CLASS_VERSION(srse::Goal, 1)
CEREAL_CLASS_VERSION(srse::BehaviourRule, 1)
CEREAL_CLASS_VERSION(srse::Corroboration, 1)
CEREAL_CLASS_VERSION(srse::DynamicPolicyMap::Node, 2)
CEREAL_CLASS_VERSION(srse::TraceEntry, 1)
CEREAL_CLASS_VERSION(srse::DynamicPolicyMap, 2)
CEREAL_CLASS_VERSION(srse::Agent, 4)
CEREAL_CLASS_VERSION(srse::TemporalToken, 1)
CEREAL_CLASS_VERSION(srse::Candidate, 2)
CEREAL_CLASS_VERSION(srse::Study, 1)
CEREAL_CLASS_VERSION(srse::Removal, 1)
CEREAL_CLASS_VERSION(srse::ValencedAttempt, 1)
CEREAL_CLASS_VERSION(srse::Suspension, 1)
CEREAL_CLASS_VERSION(srse::TrialSpec, 1)
CEREAL_CLASS_VERSION(srse::TrialResult, 2)
CEREAL_CLASS_VERSION(srse::AnimatState, 1)
CEREAL_CLASS_VERSION(srse::AnimatView, 1)
