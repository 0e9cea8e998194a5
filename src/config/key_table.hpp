/// KeyTable<S>: the declarative key list of one TOML section read into the plain struct S
/// (docs/case-file.md has one table per section with the same columns). Each Key names the
/// TOML key, the member it fills, its default (stated once: the member initializer of S,
/// unless the key is required), its admissible values (a Bound, an integer range or the
/// enum's spellings) and its meaning, and for a key of some kinds only (a wall's radius, a
/// streamline-diffusion parameter) when it applies. One table drives the reader (read_keys,
/// in table order, with the messages of TableReader; a key that does not apply is rejected
/// with its reason), the effective configuration (write_keys, the same order, every default
/// written out, keys that do not apply left out) and the settings lines of `tumble check`
/// (summary_keys). Cross-checks between keys stay in the readers, after read_keys. Internal
/// to config/.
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
  /// Whether the key applies to s (null: always), judged on the keys read before it (e.g. the
  /// kind); otherwise the reader rejects it with `not_applying(s)` and it is not written.
  std::function<bool(const S&)> applies;
  std::function<std::string(const S&)> not_applying;
  /// The default column of docs/case-file.md when it is not `default_text` ("none", "the part
  /// name", "required for `moving_wall`", ...).
  std::string doc_default;
};

template <class S>
using KeyTable = std::vector<Key<S>>;

/// A key that always applies, with its default given as TOML text ("" if required).
template <class S>
Key<S> make_key(std::string_view name, std::string default_text, std::string allowed,
                std::string_view doc, std::function<void(TableReader&, S&)> read,
                std::function<std::string(const S&)> write) {
  Key<S> k;
  k.name = name;
  k.default_text = std::move(default_text);
  k.allowed = std::move(allowed);
  k.doc = doc;
  k.read = std::move(read);
  k.write = std::move(write);
  return k;
}

/// The common form of the typed keys: member m of type T, its default the member initializer
/// (none if required), read as get(r, name, default) and written as text(value).
template <class S, class T, class Get, class Text>
Key<S> member_key(std::string_view name, T S::*m, Need need, std::string allowed,
                  std::string_view doc, Get get, Text text) {
  const std::optional<T> def = need == Need::required ? std::nullopt : std::optional<T>(S{}.*m);
  return make_key<S>(
      name, def ? text(*def) : "", std::move(allowed), doc,
      [=](TableReader& r, S& s) { s.*m = get(r, name, def); },
      [=](const S& s) { return text(s.*m); });
}

/// A floating-point key within `bound`.
template <class S>
Key<S> number_key(std::string_view name, double S::*m, Need need, Bound bound,
                  std::string_view doc) {
  return member_key(
      name, m, need, bound.describe(), doc,
      [bound](TableReader& r, std::string_view n, const std::optional<double>& d) {
        return r.number(n, d, bound);
      },
      [](double v) { return toml_text::num(v); });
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
  return make_key<S>(
      name, def ? std::to_string(*def) : "",
      "integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", doc,
      [=](TableReader& r, S& s) { s.*m = static_cast<I>(r.integer(name, def, lo, hi)); },
      [=](const S& s) { return std::to_string(s.*m); });
}

template <class S>
Key<S> bool_key(std::string_view name, bool S::*m, std::string_view doc) {
  const bool def = S{}.*m;
  return make_key<S>(
      name, toml_text::boolean(def), "boolean", doc,
      [=](TableReader& r, S& s) { s.*m = r.boolean(name, def); },
      [=](const S& s) { return toml_text::boolean(s.*m); });
}

/// A non-empty string key.
template <class S>
Key<S> string_key(std::string_view name, std::string S::*m, std::string_view doc,
                  Need need = Need::defaulted) {
  return member_key(
      name, m, need, "non-empty string", doc,
      [](TableReader& r, std::string_view n, const std::optional<std::string>& d) {
        return r.string(n, d);
      },
      [](const std::string& v) { return toml_text::str(v); });
}

/// A key of three numbers.
template <class S>
Key<S> vec3_key(std::string_view name, core::Vec3 S::*m, Need need, std::string_view doc) {
  return member_key(
      name, m, need, "3 numbers", doc,
      [](TableReader& r, std::string_view n, const std::optional<core::Vec3>& d) {
        return r.vec3(n, d);
      },
      [](const core::Vec3& v) { return toml_text::vec(v); });
}

/// An enum key: one of the spellings of E (core/enum_names.hpp).
template <class S, core::NamedEnum E>
Key<S> enum_key(std::string_view name, E S::*m, std::string_view doc) {
  const E def = S{}.*m;
  return make_key<S>(
      name, toml_text::name(def), core::allowed_names<E>(), doc,
      [=](TableReader& r, S& s) { s.*m = r.enumeration<E>(name, def); },
      [=](const S& s) { return toml_text::name(s.*m); });
}

/// A key of any type: `read(r, s)` reads it (with its own default and checks), `write(s)` gives
/// its value as TOML. `doc_default` is its default column in docs/case-file.md.
template <class S>
Key<S> custom_key(std::string_view name, std::string doc_default, std::string allowed,
                  std::string_view doc, std::function<void(TableReader&, S&)> read,
                  std::function<std::string(const S&)> write) {
  Key<S> k = make_key<S>(name, "", std::move(allowed), doc, std::move(read), std::move(write));
  k.doc_default = std::move(doc_default);
  return k;
}

/// A floating-point key without a default: read when given (within `bound`), written when set.
template <class S>
Key<S> optional_number_key(std::string_view name, std::optional<double> S::*m, Bound bound,
                           std::string_view doc) {
  Key<S> k = custom_key<S>(
      name, "none", bound.describe(), doc,
      [=](TableReader& r, S& s) {
        r.declare({name});  // known even when absent
        if (r.has(name)) s.*m = r.number(name, std::nullopt, bound);
      },
      [=](const S& s) { return toml_text::num(*(s.*m)); });
  k.written_if = [=](const S& s) { return (s.*m).has_value(); };
  return k;
}

/// `key` applies only when `cond(s)`; otherwise the reader rejects it with `reason(s)`.
template <class S>
Key<S> only_if(Key<S> key, std::type_identity_t<std::function<bool(const S&)>> cond,
               std::type_identity_t<std::function<std::string(const S&)>> reason) {
  key.applies = std::move(cond);
  key.not_applying = std::move(reason);
  return key;
}

/// `key` with `doc_default` as its default column in docs/case-file.md.
template <class S>
Key<S> documented_default(Key<S> key, std::string doc_default) {
  key.doc_default = std::move(doc_default);
  return key;
}

/// An enum key without a default: one of the spellings of E, required.
template <class S, core::NamedEnum E>
Key<S> required_enum_key(std::string_view name, E S::*m, std::string_view doc) {
  return make_key<S>(
      name, "", core::allowed_names<E>(), doc,
      [=](TableReader& r, S& s) { s.*m = r.enumeration<E>(name, std::nullopt); },
      [=](const S& s) { return toml_text::name(s.*m); });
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
  for (const Key<S>& k : table) {
    if (k.applies && !k.applies(s))
      r.reject({k.name}, k.not_applying(s));
    else
      k.read(r, s);
  }
}

/// Reads a whole table that has no cross-checks: its keys, then finish() (unknown keys).
template <class S>
void read_table(TableReader r, const KeyTable<S>& table, S& s) {
  read_keys(r, table, s);
  r.finish();
}

/// Whether key k of a table is written for s.
template <class S>
bool is_written(const Key<S>& k, const S& s) {
  return (!k.applies || k.applies(s)) && (!k.written_if || k.written_if(s));
}

/// "key = value\n" for every key of the table (in table order) that applies to s.
template <class S>
std::string write_keys(const KeyTable<S>& table, const S& s) {
  std::string out;
  for (const Key<S>& k : table)
    if (is_written(k, s)) out += std::string(k.name) + " = " + k.write(s) + "\n";
  return out;
}

/// The names of the keys of a table (e.g. to reject those of another kind).
template <class S>
std::vector<std::string_view> key_names(const KeyTable<S>& table) {
  std::vector<std::string_view> out;
  for (const Key<S>& k : table) out.push_back(k.name);
  return out;
}

}  // namespace tumble::config
