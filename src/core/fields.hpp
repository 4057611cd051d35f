// core/fields.hpp — one field list per part of the saved state, walked by everything that needs
// the fields: the state hash (here), saving and loading (io/state_archive.hpp), and inspect.
//
// A struct or component of the saved state declares its fields once:
//
//   SRSE_FIELDS(Goal, "goal") {
//     v("sign", s.sign), v("priority", s.priority), v("asserted", s.asserted), v("rewarded", s.rewarded);
//   }
//
// which defines `for_each_field(s, v)` for Goal and const Goal, calling v(name, field) for each
// (a class whose members are private says SRSE_FIELDS_ACCESS(Type) in its body). A field added
// to a list is thereby hashed, saved, loaded and shown; only its check (in the owner's
// `loaded`, below) is written by hand. A field is one of:
//   - a member: integers, enums, doubles, bools, std::string, std::vector, std::array,
//     std::pair of these, and structs or components that have a field list themselves (saved
//     as a nested class of their own);
//   - part(c): a component whose fields are the owner's own, in place (no class of its own):
//     how the Agent's list names its components;
//   - saved(view, into): a field whose saved form is not a member (the store's hypotheses,
//     assembled from its indices): `view` is what is hashed, saved and shown — a value, or a
//     sequence(n, each) that yields its n elements without copying the state — and a loaded
//     value goes `into` a member of the component's loading form (a LoadingSlot, below), or
//     to a setter<T>(f).
//
// A field added to a class that files already hold is written v("name", s.name, N), where N is
// the class's new version (CEREAL_CLASS_VERSION, raised to N in io/state_archive.hpp), or
// v("name", s.name, N, before) when a state of before N behaves as if the field held `before`
// (otherwise: its value-initialised value, 0, false or empty). A file written before N loads
// with the field at `before`, and the hash leaves the field out while it holds `before`, so a
// state the older version could hold hashes as it did then. The saved order is the version
// order: the fields of version 1 in list order, parts included, then those of version 2, ...
// (a field added later goes after every earlier one, wherever it stands in its list).
//
// A type whose loaded fields must be checked and its indices rebuilt declares
// `void loaded(T&)` (found by argument-dependent lookup): the loader calls it after the
// fields, and it throws std::invalid_argument naming what is inconsistent.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>
#include <memory>
#include <string>
#include <tuple>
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

/// In the body of a class whose field list names private members.
#define SRSE_FIELDS_ACCESS(Type)                                                              \
  template <class S, class V>                                                                 \
    requires std::is_same_v<std::remove_const_t<S>, Type>                                     \
  friend void for_each_field(S& s, V&& v)

/// A component whose fields are its owner's, in place.
template <class C>
struct Part {
  C& component;
};
template <class C>
Part<C> part(C& c) { return {c}; }

/// A sequence of `n` elements yielded by each(f), which calls f(element) for each in order.
template <class Each>
struct Sequence {
  std::size_t n;
  Each each;
  std::size_t size() const { return n; }
};
template <class Each>
Sequence<Each> sequence(std::size_t n, Each each) { return {n, std::move(each)}; }

/// Loads a value of type T by handing it to fn (a component that keeps it in another form).
template <class T, class Fn>
struct Setter {
  using value_type = T;
  Fn fn;
};
template <class T, class Fn>
Setter<T, Fn> setter(Fn fn) { return {std::move(fn)}; }

/// A field saved as `view` and loaded into `into` (a member, or a Setter).
template <class View, class Into>
struct Saved {
  View view;
  Into into;
};
template <class View, class Into>
Saved<View, Into> saved(View view, Into&& into) { return {std::move(view), std::forward<Into>(into)}; }

/// Where a component keeps what a saved state gave until it is checked (a loading form for
/// saved(view, into)): made when a state is loaded, else only a null pointer, so that a
/// component made often (a map set aside at every decision) does not pay for it. A copy is empty.
template <class T>
class LoadingSlot {
 public:
  LoadingSlot() = default;
  LoadingSlot(const LoadingSlot&) {}
  LoadingSlot& operator=(const LoadingSlot&) {
    value_.reset();
    return *this;
  }
  LoadingSlot(LoadingSlot&&) noexcept = default;
  LoadingSlot& operator=(LoadingSlot&&) noexcept = default;
  /// For loading: made on first use.
  T& get() {
    if (!value_) value_ = std::make_unique<T>();
    return *value_;
  }
  /// For saving (not read): an empty one.
  const T& get() const {
    static const T none{};
    return value_ ? *value_ : none;
  }
  /// Whether a loader has filled it since the last take().
  bool made() const { return value_ != nullptr; }
  /// What was loaded (an empty T if nothing was), leaving the slot empty.
  T take() {
    T v = value_ ? std::move(*value_) : T{};
    value_.reset();
    return v;
  }

 private:
  std::unique_ptr<T> value_;
};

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
template <class T>
struct IsPart : std::false_type {};
template <class C>
struct IsPart<Part<C>> : std::true_type {};
template <class T>
struct IsSequence : std::false_type {};
template <class E>
struct IsSequence<Sequence<E>> : std::true_type {};
template <class T>
struct IsSetter : std::false_type {};
template <class T, class F>
struct IsSetter<Setter<T, F>> : std::true_type {};
template <class T>
struct IsSaved : std::false_type {};
template <class V, class I>
struct IsSaved<Saved<V, I>> : std::true_type {};

/// When a field first appears: its class version, and the value a state of before it holds
/// (nullptr: the field type's value-initialised value). `Later`: the list gave a version (only
/// such a field can be left out of the hash). Converts to the version.
template <class F, bool Later = true>
struct Since {
  std::uint32_t version = 1;
  const F* before = nullptr;
  operator std::uint32_t() const { return version; }
};

namespace detail {

// Every field of x, parts expanded in place, each as fn(name, field, Since).
template <class T, class Fn>
void walk_flat(T& x, Fn& fn) {
  for_each_field(x, [&fn](const char* name, auto&& f, const auto&... extra) {
    using F = std::remove_reference_t<decltype(f)>;
    using Plain = std::remove_cv_t<F>;
    if constexpr (IsPart<Plain>::value) {
      walk_flat(f.component, fn);
    } else if constexpr (sizeof...(extra) == 0) {
      fn(name, f, Since<Plain, false>{});
    } else if constexpr (sizeof...(extra) == 1) {
      fn(name, f, Since<Plain>{static_cast<std::uint32_t>(extra)...});
    } else {
      static_assert(sizeof...(extra) == 2, "a field is v(name, field[, since[, before]])");
      const auto& [version, before] = std::forward_as_tuple(extra...);
      if constexpr (std::is_same_v<std::remove_cvref_t<decltype(before)>, Plain>) {
        fn(name, f, Since<Plain>{static_cast<std::uint32_t>(version), &before});
      } else {
        const Plain value = static_cast<Plain>(before);
        fn(name, f, Since<Plain>{static_cast<std::uint32_t>(version), &value});
      }
    }
  });
}

template <class T>
std::uint32_t latest_version(T& x) {
  std::uint32_t top = 1;
  auto note = [&top](const char*, auto&, auto since) {
    if (since.version > top) top = since.version;
  };
  walk_flat(x, note);
  return top;
}

}  // namespace detail

/// Every field of `x` in saved order (version 1 first; parts expanded in place), as
/// fn(name, field, since). The one walk every user of the fields goes through.
template <class T, class Fn>
void for_each_saved_field(T& x, Fn&& fn) {
  // The list is the same for every value of a type: its versions are counted once.
  static const std::uint32_t top = detail::latest_version(x);
  for (std::uint32_t version = 1; version <= top; ++version) {
    auto in_version = [&fn, version](const char* name, auto& f, auto since) {
      if (since.version == version) fn(name, f, since);
    };
    detail::walk_flat(x, in_version);
  }
}

/// True for a struct with a field list.
template <class T>
concept HasFields = requires(T& t) { for_each_field(t, [](const char*, auto&&, auto...) {}); };

/// True for a type whose loading form is checked after its fields are read (`loaded`).
template <class T>
concept ChecksLoaded = requires(T& t) { loaded(t); };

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
  } else if constexpr (IsSequence<T>::value) {
    sink.size(x.size());
    x.each([&sink](const auto& e) { write_value(sink, e); });
  } else if constexpr (IsSaved<T>::value) {
    write_value(sink, x.view);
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

/// Every field of a listed struct, in saved order.
template <class Sink, class T>
void write_fields(Sink& sink, const T& x) {
  for_each_saved_field(x, [&sink](const char*, const auto& f, auto) { write_value(sink, f); });
}

/// True when `f`, a field the list gave a version, holds the value a state of before that
/// version holds; false for a field of the first version.
template <class F, bool Later>
bool holds_before(const F& f, const Since<F, Later>& since) {
  if constexpr (!Later) {
    return false;
  } else if constexpr (IsSaved<F>::value) {  // (a view has no before value of its own)
    return since.version > 1 && holds_before(f.view, Since<std::remove_cv_t<decltype(f.view)>>{since.version});
  } else if constexpr (IsSequence<F>::value) {
    return since.version > 1 && f.size() == 0;
  } else {
    static_assert(std::equality_comparable<F>,
                  "a field added in a later version needs == (to be left out at its before value)");
    if (since.version <= 1) return false;
    return since.before != nullptr ? f == *since.before : f == F{};
  }
}

/// The state hash's sink: integers and sizes as u64, doubles by bit pattern, strings with their
/// length, nested structs field by field. A field that first appears in a later version of its
/// class is left out while it holds its before value (see the top).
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
  template <class T>
  void nested(const T& x) {
    for_each_saved_field(x, [this](const char*, const auto& f, auto since) {
      if (holds_before(f, since)) return;
      write_value(*this, f);
    });
  }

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
