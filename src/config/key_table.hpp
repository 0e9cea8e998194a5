/// KeyTable<S>: the declarative key list of one TOML section read into the plain struct S
/// (docs/case-file.md has one table per section with the same columns). Each Key names the
/// TOML key, the member it fills, its default (stated once: the member initializer of S,
/// unless the key is required), its admissible values (a Bound, an integer range or the
/// enum's spellings) and its meaning. One table drives the reader (read_keys, in table order,
/// with the messages of TableReader) and the effective configuration (write_keys, the same
/// order, every default written out). Internal to config/.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "config/toml_reader.hpp"
#include "config/toml_writer.hpp"
#include "core/enum_names.hpp"

namespace tumble::config {

/// Whether a key has a default (the member initializer) or must be given.
enum class Need { defaulted, required };

template <class S>
struct Key {
  std::string_view name;
  std::string default_text;  ///< the default as TOML ("2.0", "\"out\"", "true"); "" if required
  std::string allowed;       ///< "> 0", "in [0, 9223372036854775807]", "'a', 'b'", "boolean", ...
  std::string_view doc;
  std::function<void(TableReader&, S&)> read;
  std::function<std::string(const S&)> write;  ///< the value as TOML text
  /// Written to the effective configuration only when this holds (null: always); e.g. a key
  /// the reader refuses in a combination.
  std::function<bool(const S&)> written_if;
};

template <class S>
using KeyTable = std::vector<Key<S>>;

/// A floating-point key within `bound`.
template <class S>
Key<S> number_key(std::string_view name, double S::*m, Need need, Bound bound,
                  std::string_view doc) {
  const std::optional<double> def =
      need == Need::required ? std::nullopt : std::optional<double>(S{}.*m);
  return {name,
          def ? toml_text::num(*def) : "",
          bound.describe(),
          doc,
          [=](TableReader& r, S& s) { s.*m = r.number(name, def, bound); },
          [=](const S& s) { return toml_text::num(s.*m); },
          {}};
}

/// An integer key in [lo, hi] (any integral member type).
template <class S, class I>
requires std::is_integral_v<I> &&
    (!std::is_same_v<I, bool>)Key<S> integer_key(std::string_view name, I S::*m, Need need,
                                                 std::int64_t lo, std::int64_t hi,
                                                 std::string_view doc) {
  const std::optional<std::int64_t> def =
      need == Need::required ? std::nullopt
                             : std::optional<std::int64_t>(static_cast<std::int64_t>(S{}.*m));
  return {name,
          def ? std::to_string(*def) : "",
          "integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
          doc,
          [=](TableReader& r, S& s) { s.*m = static_cast<I>(r.integer(name, def, lo, hi)); },
          [=](const S& s) { return std::to_string(s.*m); },
          {}};
}

template <class S>
Key<S> bool_key(std::string_view name, bool S::*m, std::string_view doc) {
  const bool def = S{}.*m;
  return {name,
          toml_text::boolean(def),
          "boolean",
          doc,
          [=](TableReader& r, S& s) { s.*m = r.boolean(name, def); },
          [=](const S& s) { return toml_text::boolean(s.*m); },
          {}};
}

/// A non-empty string key.
template <class S>
Key<S> string_key(std::string_view name, std::string S::*m, std::string_view doc,
                  Need need = Need::defaulted) {
  const std::optional<std::string> def =
      need == Need::required ? std::nullopt : std::optional<std::string>(S{}.*m);
  return {name,
          def ? toml_text::str(*def) : "",
          "non-empty string",
          doc,
          [=](TableReader& r, S& s) { s.*m = r.string(name, def); },
          [=](const S& s) { return toml_text::str(s.*m); },
          {}};
}

/// A key of three numbers.
template <class S>
Key<S> vec3_key(std::string_view name, core::Vec3 S::*m, Need need, std::string_view doc) {
  const std::optional<core::Vec3> def =
      need == Need::required ? std::nullopt : std::optional<core::Vec3>(S{}.*m);
  return {name,
          def ? toml_text::vec(*def) : "",
          "3 numbers",
          doc,
          [=](TableReader& r, S& s) { s.*m = r.vec3(name, def); },
          [=](const S& s) { return toml_text::vec(s.*m); },
          {}};
}

/// An enum key: one of the spellings of E (core/enum_names.hpp).
template <class S, core::NamedEnum E>
Key<S> enum_key(std::string_view name, E S::*m, std::string_view doc) {
  const E def = S{}.*m;
  return {name,
          toml_text::name(def),
          core::allowed_names<E>(),
          doc,
          [=](TableReader& r, S& s) { s.*m = r.enumeration<E>(name, def); },
          [=](const S& s) { return toml_text::name(s.*m); },
          {}};
}

/// `key` written to the effective configuration only when `cond(s)`.
template <class S>
Key<S> written_if(Key<S> key, std::function<bool(const S&)> cond) {
  key.written_if = std::move(cond);
  return key;
}

/// Reads every key of the table into s, in table order (finish() is the caller's: a section
/// may have more than its table).
template <class S>
void read_keys(TableReader& r, const KeyTable<S>& table, S& s) {
  for (const Key<S>& k : table) k.read(r, s);
}

/// "key = value\n" for every key of the table (in table order) that applies to s.
template <class S>
std::string write_keys(const KeyTable<S>& table, const S& s) {
  std::string out;
  for (const Key<S>& k : table)
    if (!k.written_if || k.written_if(s)) out += std::string(k.name) + " = " + k.write(s) + "\n";
  return out;
}

}  // namespace tumble::config
