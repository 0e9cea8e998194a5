/// Case-file spellings of option enums, defined once next to each enum: the module that
/// defines an enum E also defines, in E's namespace, the overload
///   constexpr core::EnumNames<E> enum_names(E) { return {{"spelling", E::value}, ...}; }
/// (found by argument-dependent lookup; the order of the entries is the order in which
/// allowed_names lists them), or for spellings in the enum's declaration order
///   constexpr auto enum_names(E) { return core::in_order<E>({"first", "second"}); }.
///   core::to_string, core::enum_from_string and
/// core::allowed_names then serve every such enum: config reads the case file straight into
/// the module's enum with them, and the effective configuration, the `tumble check` summary
/// and the checkpoints write them back. No physics. Call core::to_string qualified: a module
/// may have its own to_string for its enum, which argument-dependent lookup would prefer.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace tumble::core {

/// The spellings of the values of E (at most kMax), in listing order.
template <class E>
class EnumNames {
 public:
  using Entry = std::pair<std::string_view, E>;
  static constexpr std::size_t kMax = 8;

  constexpr EnumNames(std::initializer_list<Entry> entries = {}) {
    for (const Entry& e : entries) add(e.first, e.second);
  }
  constexpr void add(std::string_view name, E value) { entries_[size_++] = {name, value}; }
  constexpr const Entry* begin() const { return entries_.data(); }
  constexpr const Entry* end() const { return entries_.data() + size_; }

 private:
  std::array<Entry, kMax> entries_{};
  std::size_t size_ = 0;
};

/// The spellings of the values 0, 1, ... of E in this order (an enum whose values count up
/// from 0, listed in declaration order; later values without a spelling are not spelled).
template <class E>
constexpr EnumNames<E> in_order(std::initializer_list<std::string_view> spellings) {
  EnumNames<E> out{};
  int value = 0;
  for (const std::string_view s : spellings) out.add(s, static_cast<E>(value++));
  return out;
}

/// An enum whose module names its values (the enum_names overload above).
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  { enum_names(e) } -> std::same_as<EnumNames<E>>;
};

/// The spellings of E.
template <NamedEnum E>
constexpr EnumNames<E> names_of() {
  return enum_names(E{});
}

/// Case-file spelling of an enum value ("?" for a value without one).
template <NamedEnum E>
constexpr std::string_view to_string(E value) {
  for (const auto& [name, v] : names_of<E>())
    if (v == value) return name;
  return "?";
}

/// Enum value of a case-file spelling, or nullopt.
template <NamedEnum E>
constexpr std::optional<E> enum_from_string(std::string_view name) {
  for (const auto& [n, v] : names_of<E>())
    if (n == name) return v;
  return std::nullopt;
}

/// "'a', 'b', 'c'": the allowed spellings, for error messages and docs.
template <NamedEnum E>
std::string allowed_names() {
  std::string out;
  for (const auto& [name, v] : names_of<E>()) {
    if (!out.empty()) out += ", ";
    out += '\'';  // appended piecewise: "'" + std::string + "'" trips GCC 12's -Wrestrict
    out += name;
    out += '\'';
  }
  return out;
}

}  // namespace tumble::core
