// core/fields.hpp — one field list per state struct, walked by everything that needs the
// fields: the state hash (here), saving and loading (io/state_archive.hpp), and inspect.
//
// A struct of the saved state declares its fields once, in the order they are saved:
//
//   SRSE_FIELDS(Goal, "goal") {
//     v("sign", s.sign); v("priority", s.priority); v("asserted", s.asserted); v("rewarded", s.rewarded);
//   }
//
// which defines `for_each_field(s, v)` for Goal and const Goal, calling v(name, field) for each.
// A field added to a list is thereby hashed, saved, loaded and shown; only its validation (in
// the struct's from_state or restore) is written by hand.
//
// A field added to a struct that files already hold is written v("name", s.name, N), where N is
// the struct's new class version (CEREAL_CLASS_VERSION, raised to N in io/state_archive.hpp):
// a file written before it loads with the field at its default. Visitors therefore take an
// optional third argument, the version the field first appears in (1 when absent).
//
// Field types are: integers, enums, doubles, bools, std::string, std::vector, std::array,
// std::pair of these, and structs that have a field list themselves.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "srse/types.hpp"

namespace srse {

/// Defines for_each_field for `Type` (and const Type); the body sees the struct as `s` and the
/// visitor as `v`. `label` names the struct in messages ("hypothesis state version 2 ...").
#define SRSE_FIELDS(Type, label)                                                              \
  constexpr const char* field_list_label(const Type*) { return label; }                      \
  template <class S, class V>                                                                 \
    requires std::is_same_v<std::remove_const_t<S>, Type>                                     \
  void for_each_field(S& s, V&& v)

/// True for a struct with a field list.
template <class T>
concept HasFields = requires(T& t) { for_each_field(t, [](const char*, auto&, auto...) {}); };

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class T, std::size_t N>
struct IsArray<std::array<T, N>> : std::true_type {};
template <class T>
struct IsPair : std::false_type {};
template <class T, class U>
struct IsPair<std::pair<T, U>> : std::true_type {};

/// Writes a value into a sink, the one order and shape shared by the state hash and the saved
/// payload: a container's size before its elements (an array has none), a pair's two halves,
/// and a listed struct through the sink's nested() (which recurses, or hands it to an archive).
/// A Sink has number(x), boolean(b), string(s), size(n) and nested(x).
template <class Sink, class T>
void write_value(Sink& sink, const T& x) {
  if constexpr (std::is_same_v<T, bool>) {
    sink.boolean(x);
  } else if constexpr (std::is_enum_v<T>) {
    sink.number(static_cast<std::underlying_type_t<T>>(x));
  } else if constexpr (std::is_arithmetic_v<T>) {
    sink.number(x);
  } else if constexpr (std::is_same_v<T, std::string>) {
    sink.string(x);
  } else if constexpr (IsVector<T>::value) {
    sink.size(x.size());
    for (const auto& e : x) write_value(sink, e);
  } else if constexpr (IsArray<T>::value) {
    for (const auto& e : x) write_value(sink, e);
  } else if constexpr (IsPair<T>::value) {
    write_value(sink, x.first);
    write_value(sink, x.second);
  } else {
    static_assert(HasFields<T>, "a state field must be a number, string, container or listed struct");
    sink.nested(x);
  }
}

/// Every field of a listed struct, in list order.
template <class Sink, class T>
void write_fields(Sink& sink, const T& x) {
  for_each_field(x, [&sink](const char*, const auto& f, auto...) { write_value(sink, f); });
}

/// The state hash's sink: integers and sizes as u64, doubles by bit pattern, strings with their
/// length, nested structs field by field.
class FieldHasher {
 public:
  explicit FieldHasher(StateHasher& h) : h_(h) {}
  template <class N>
  void number(N x) {
    if constexpr (std::is_floating_point_v<N>) h_.f64(static_cast<double>(x));
    else h_.u64(static_cast<std::uint64_t>(x));
  }
  void boolean(bool b) { h_.u64(b ? 1 : 0); }
  void string(const std::string& s) { h_.str(s); }
  void size(std::size_t n) { h_.u64(n); }
  /// A field that first appears in a later version of its struct is left out of the hash while
  /// it holds its default value: a state that the older version could hold hashes as it did
  /// then, so replays recorded before the field existed still verify.
  /// The default is the field's value in a default-constructed struct (a member initialiser
  /// counts: min_evidence = 20 is at its default when it is 20).
  template <class T>
  void nested(const T& x) {
    static const std::vector<const void*> defaults = default_fields<T>();
    std::size_t i = 0;
    for_each_field(x, [this, &i](const char*, const auto& f, auto... since) {
      const std::size_t at = i++;
      if constexpr (sizeof...(since) > 0) {
        using F = std::remove_cvref_t<decltype(f)>;
        static_assert(std::equality_comparable<F>,
                      "a field added in a later version needs == (to be left out at its default)");
        if ((std::uint32_t(since) + ... + 0) > 1 && f == *static_cast<const F*>(defaults[at])) return;
      }
      write_value(*this, f);
    });
  }

 private:
  /// The address of every field of one default-constructed T, in list order (kept for the
  /// program's life; the same walk in the same order makes index i the same field).
  template <class T>
  static std::vector<const void*> default_fields() {
    static const T value{};
    std::vector<const void*> out;
    for_each_field(value, [&out](const char*, const auto& f, auto...) { out.push_back(&f); });
    return out;
  }

 public:

 private:
  StateHasher& h_;
};

/// FNV-1a 64 over every field of `value` (its field list, recursively).
template <class T>
std::uint64_t hash_fields(const T& value) {
  StateHasher h;
  FieldHasher sink(h);
  write_value(sink, value);
  return h.value();
}

}  // namespace srse
