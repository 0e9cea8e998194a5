/// TableReader: typed access to one TOML table of a case file for the schema (case_schema.cpp).
/// Reads required and optional values by key, records the key path ("dem.materials[1].density")
/// and source line of everything it reads, checks types (an integer is accepted where a float
/// is expected) and ranges, and at finish() reports any key it was never asked for as unknown,
/// suggesting the closest known key. Every failure is a core::InputError(file, line, key path).
#pragma once

#include <toml++/toml.h>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/enum_names.hpp"
#include "core/vec3.hpp"

namespace tumble::config {

/// State shared by all readers of one file: the file name and the key -> line record.
struct ReadContext {
  std::string file;
  std::map<std::string, int>* key_lines = nullptr;
};

/// Admissible interval of a number; open or closed at either end.
struct Bound {
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;
  std::string describe() const;  ///< "> 0", ">= 0", "in (-1, 0.5)", ...
};
inline constexpr double kHuge = 1e308;
Bound positive();      ///< (0, inf)
Bound non_negative();  ///< [0, inf)
Bound any_number();

/// Damerau-Levenshtein (optimal string alignment) distance, for "did you mean" suggestions.
int edit_distance(std::string_view a, std::string_view b);
/// The candidate closest to `word` if it is plausibly a misspelling, else "".
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

class TableReader {
 public:
  /// `table` may be null for an absent optional table (every key is then missing);
  /// `line` is the table's own line (for an absent table: the parent's line).
  TableReader(const toml::table* table, std::string path, int line, ReadContext& ctx);

  const std::string& path() const { return path_; }
  int line() const { return line_; }
  const std::string& file() const { return ctx_->file; }
  bool present() const { return table_ != nullptr; }
  /// "path.key" (or "key" at the root).
  std::string key_path(std::string_view key) const;
  /// Whether the key is present (does not consume it).
  bool has(std::string_view key) const;
  /// Line of the key's value, or of the table when the key is absent.
  int line_of(std::string_view key) const;

  /// Throws InputError naming this table's file, the key's line and its path.
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;

  double number(std::string_view key, std::optional<double> def, Bound bound = any_number());
  std::int64_t integer(std::string_view key, std::optional<std::int64_t> def, std::int64_t lo,
                       std::int64_t hi);
  bool boolean(std::string_view key, std::optional<bool> def);
  /// A string; non-empty unless allow_empty.
  std::string string(std::string_view key, std::optional<std::string> def,
                     bool allow_empty = false);
  core::Vec3 vec3(std::string_view key, std::optional<core::Vec3> def);
  std::vector<std::string> strings(std::string_view key, std::optional<std::size_t> exact_size);
  std::vector<std::int64_t> integers(std::string_view key,
                                     std::optional<std::vector<std::int64_t>> def);
  /// An array of [a, b] number pairs, e.g. a profile table.
  std::vector<std::array<double, 2>> pairs(std::string_view key);

  template <core::NamedEnum E>
  E enumeration(std::string_view key, std::optional<E> def) {
    const std::string name =
        def ? string(key, std::string(core::to_string(*def))) : string(key, std::nullopt);
    if (const auto e = core::enum_from_string<E>(name)) return *e;
    std::vector<std::string> names;
    for (const auto& entry : core::names_of<E>()) names.emplace_back(entry.first);
    const std::string guess = closest_match(name, names);
    fail(key, "unknown value '" + name + "'; allowed: " + core::allowed_names<E>() +
                  (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
  }

  /// Sub-table; an absent key gives a reader with present() == false.
  TableReader table(std::string_view key);
  /// Array of tables [[key]] (empty when absent); element i has path "path.key[i]".
  std::vector<TableReader> tables(std::string_view key);

  /// Declares keys that exist in the schema but do not apply here (e.g. `radius` for a plane
  /// wall): present ones are an error with `reason`.
  void reject(std::initializer_list<std::string_view> keys, const std::string& reason);

  /// Marks keys as known without reading them (so that finish() can run early).
  void declare(std::initializer_list<std::string_view> keys);

  /// Reports the first key that was never read (in file order) as unknown.
  void finish() const;

 private:
  /// The node of a key, marking it known; null when absent. Records its line.
  const toml::node* find(std::string_view key);
  /// find(key); an absent key is missing (an error) unless it has a default (then null).
  const toml::node* given(std::string_view key, bool has_default);
  [[noreturn]] void missing(std::string_view key) const;
  [[noreturn]] void fail_at(const toml::node& n, const std::string& key_path,
                            const std::string& what) const;
  double to_number(const toml::node& n, const std::string& key_path) const;

  const toml::table* table_;
  std::string path_;
  int line_;
  ReadContext* ctx_;
  std::set<std::string, std::less<>> known_;
  std::string absent_hint_;  ///< absent table: a close key of the parent (misspelt table name?)
};

}  // namespace tumble::config
