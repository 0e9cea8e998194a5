/// TableReader implementation: typed look-ups, ranges, unknown-key detection, suggestions.
#include "config/toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/error.hpp"

namespace tumble::config {

namespace {

int line_of_node(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string type_name(const toml::node& n) {
  using T = toml::node_type;
  static constexpr std::pair<T, const char*> kNames[] = {{T::table, "a table"},
                                                         {T::array, "an array"},
                                                         {T::string, "a string"},
                                                         {T::integer, "an integer"},
                                                         {T::floating_point, "a float"},
                                                         {T::boolean, "a boolean"},
                                                         {T::date, "a date"},
                                                         {T::time, "a time"},
                                                         {T::date_time, "a date-time"}};
  for (const auto& [type, name] : kNames)
    if (n.type() == type) return name;
  return "nothing";
}

std::string number_text(double v) { return fmt::format("{}", v); }

}  // namespace

bool Bound::contains(double v) const {
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Bound::describe() const {
  const bool has_lo = lo > -kHuge, has_hi = hi < kHuge;
  if (has_lo && has_hi)
    return fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", number_text(lo), number_text(hi),
                       hi_open ? ")" : "]");
  if (has_lo) return fmt::format("{} {}", lo_open ? ">" : ">=", number_text(lo));
  if (has_hi) return fmt::format("{} {}", hi_open ? "<" : "<=", number_text(hi));
  return "finite";
}

Bound positive() { return Bound{0.0, kHuge, true, false}; }
Bound non_negative() { return Bound{0.0, kHuge, false, false}; }
Bound any_number() { return Bound{}; }

int edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);  // transposition
    }
  return d[n][m];
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  // A misspelling changes at most about a third of a word; short words allow one edit.
  const std::size_t len = word.size();
  const int limit = len <= 3 ? 1 : (len <= 6 ? 2 : 3);
  std::string best;
  int best_d = limit + 1;
  for (const std::string& c : candidates) {
    const int dist = edit_distance(word, c);
    if (dist < best_d) {
      best_d = dist;
      best = c;
    }
  }
  return best;
}

TableReader::TableReader(const toml::table* table, std::string path, int line, ReadContext& ctx)
    : table_(table), path_(std::move(path)), line_(line), ctx_(&ctx) {
  if (table_ && ctx_->key_lines && !path_.empty()) (*ctx_->key_lines)[path_] = line_;
}

std::string TableReader::key_path(std::string_view key) const {
  if (key.empty()) return path_;
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool TableReader::has(std::string_view key) const { return table_ && table_->get(key) != nullptr; }

int TableReader::line_of(std::string_view key) const {
  if (table_ && !key.empty())
    if (const toml::node* n = table_->get(key)) return line_of_node(*n);
  return line_;
}

void TableReader::fail(std::string_view key, const std::string& what) const {
  throw core::InputError(ctx_->file, line_of(key), key_path(key), what);
}

void TableReader::fail_at(const toml::node& n, const std::string& key_path,
                          const std::string& what) const {
  throw core::InputError(ctx_->file, line_of_node(n), key_path, what);
}

const toml::node* TableReader::find(std::string_view key) {
  known_.emplace(key);
  if (!table_) return nullptr;
  const toml::node* n = table_->get(key);
  if (n && ctx_->key_lines) (*ctx_->key_lines)[key_path(key)] = line_of_node(*n);
  return n;
}

const toml::node* TableReader::given(std::string_view key, bool has_default) {
  const toml::node* n = find(key);
  if (!n && !has_default) missing(key);
  return n;
}

void TableReader::missing(std::string_view key) const {
  std::string what = "missing required key";
  if (!table_) {
    what += " (table [" + path_ + "] is absent" + absent_hint_ + ")";
  } else {
    // A present but unread key that is close to the missing one is probably a misspelling.
    for (const auto& [k, node] : *table_) {
      if (known_.count(k.str()) != 0) continue;
      if (!closest_match(k.str(), {std::string(key)}).empty()) {
        what += fmt::format(" (found unknown key '{}' at line {}: misspelt?)", k.str(),
                            line_of_node(node));
        break;
      }
    }
  }
  fail(key, what);
}

double TableReader::to_number(const toml::node& n, const std::string& kp) const {
  double v = 0;
  if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else {
    fail_at(n, kp, "expected a number, got " + type_name(n));
  }
  if (!std::isfinite(v)) fail_at(n, kp, "must be a finite number");
  return v;
}

double TableReader::number(std::string_view key, std::optional<double> def, Bound bound) {
  const toml::node* n = given(key, def.has_value());
  if (!n) return *def;
  const double v = to_number(*n, key_path(key));
  if (!bound.contains(v))
    fail(key, fmt::format("must be {} (got {})", bound.describe(), number_text(v)));
  return v;
}

std::int64_t TableReader::integer(std::string_view key, std::optional<std::int64_t> def,
                                  std::int64_t lo, std::int64_t hi) {
  const toml::node* n = given(key, def.has_value());
  if (!n) return *def;
  const auto* i = n->as_integer();
  if (!i) fail(key, "expected an integer, got " + type_name(*n));
  const std::int64_t v = i->get();
  if (v < lo || v > hi) fail(key, fmt::format("must be in [{}, {}] (got {})", lo, hi, v));
  return v;
}

bool TableReader::boolean(std::string_view key, std::optional<bool> def) {
  const toml::node* n = given(key, def.has_value());
  if (!n) return *def;
  const auto* b = n->as_boolean();
  if (!b) fail(key, "expected a boolean (true or false), got " + type_name(*n));
  return b->get();
}

std::string TableReader::string(std::string_view key, std::optional<std::string> def,
                                bool allow_empty) {
  const toml::node* n = given(key, def.has_value());
  if (!n) return *def;
  const auto* s = n->as_string();
  if (!s) fail(key, "expected a string, got " + type_name(*n));
  if (!allow_empty && s->get().empty()) fail(key, "must not be empty");
  return s->get();
}

core::Vec3 TableReader::vec3(std::string_view key, std::optional<core::Vec3> def) {
  const toml::node* n = given(key, def.has_value());
  if (!n) return *def;
  const auto* a = n->as_array();
  if (!a || a->size() != 3)
    fail(key, "expected an array of 3 numbers [x, y, z], got " +
                  (a ? fmt::format("{} elements", a->size()) : type_name(*n)));
  core::Vec3 v;
  for (int c = 0; c < 3; ++c)
    v[c] = to_number(*a->get(static_cast<std::size_t>(c)), fmt::format("{}[{}]", key_path(key), c));
  return v;
}

std::vector<std::string> TableReader::strings(std::string_view key,
                                              std::optional<std::size_t> exact_size) {
  const toml::node* n = find(key);
  if (!n) missing(key);
  const auto* a = n->as_array();
  if (!a) fail(key, "expected an array of strings, got " + type_name(*n));
  if (exact_size && a->size() != *exact_size)
    fail(key, fmt::format("expected {} strings, got {}", *exact_size, a->size()));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* s = a->get(i)->as_string();
    if (!s || s->get().empty())
      fail_at(*a->get(i), fmt::format("{}[{}]", key_path(key), i), "expected a non-empty string");
    out.push_back(s->get());
  }
  return out;
}

std::vector<std::int64_t> TableReader::integers(std::string_view key,
                                                std::optional<std::vector<std::int64_t>> def) {
  const toml::node* n = given(key, def.has_value());
  if (!n) return *def;
  const auto* a = n->as_array();
  if (!a) fail(key, "expected an array of integers, got " + type_name(*n));
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* v = a->get(i)->as_integer();
    if (!v) {
      fail_at(*a->get(i), fmt::format("{}[{}]", key_path(key), i),
              "expected an integer, got " + type_name(*a->get(i)));
    }
    out.push_back(v->get());
  }
  return out;
}

std::vector<std::array<double, 2>> TableReader::pairs(std::string_view key) {
  const toml::node* n = find(key);
  if (!n) missing(key);
  const auto* a = n->as_array();
  if (!a) fail(key, "expected an array of [a, b] pairs, got " + type_name(*n));
  std::vector<std::array<double, 2>> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string kp = fmt::format("{}[{}]", key_path(key), i);
    const auto* row = a->get(i)->as_array();
    if (!row || row->size() != 2) fail_at(*a->get(i), kp, "expected a pair of numbers [a, b]");
    out.push_back({to_number(*row->get(0), kp + "[0]"), to_number(*row->get(1), kp + "[1]")});
  }
  return out;
}

TableReader TableReader::table(std::string_view key) {
  const toml::node* n = find(key);
  if (!n) {
    TableReader absent(nullptr, key_path(key), line_, *ctx_);
    if (table_) {
      for (const auto& [k, node] : *table_) {
        if (known_.count(k.str()) != 0 || closest_match(k.str(), {std::string(key)}).empty())
          continue;
        absent.absent_hint_ = fmt::format("; found unknown key '{}' at line {}: misspelt?",
                                          key_path(k.str()), line_of_node(node));
        break;
      }
    }
    return absent;
  }
  const auto* t = n->as_table();
  if (!t) fail(key, "expected a table [" + key_path(key) + "], got " + type_name(*n));
  return TableReader(t, key_path(key), line_of_node(*n), *ctx_);
}

std::vector<TableReader> TableReader::tables(std::string_view key) {
  const toml::node* n = find(key);
  std::vector<TableReader> out;
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a) {
    fail(key, "expected an array of tables: write [[" + key_path(key) + "]] (got " + type_name(*n) +
                  ")");
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string kp = fmt::format("{}[{}]", key_path(key), i);
    const auto* t = a->get(i)->as_table();
    if (!t) fail_at(*a->get(i), kp, "expected a table, got " + type_name(*a->get(i)));
    out.emplace_back(t, kp, line_of_node(*t), *ctx_);
  }
  return out;
}

void TableReader::reject(std::initializer_list<std::string_view> keys, const std::string& reason) {
  for (std::string_view k : keys) {
    known_.emplace(k);
    if (has(k)) fail(k, reason);
  }
}

void TableReader::declare(std::initializer_list<std::string_view> keys) {
  for (std::string_view k : keys) known_.emplace(k);
}

void TableReader::finish() const {
  if (!table_) return;
  const toml::node* worst = nullptr;
  std::string worst_key;
  for (const auto& [k, node] : *table_) {
    if (known_.count(k.str()) != 0) continue;
    if (!worst || line_of_node(node) < line_of_node(*worst)) {
      worst = &node;
      worst_key = k.str();
    }
  }
  if (!worst) return;
  const std::vector<std::string> candidates(known_.begin(), known_.end());
  const std::string guess = closest_match(worst_key, candidates);
  std::string what = "unknown key";
  if (!guess.empty()) {
    what += " (did you mean '" + key_path(guess) + "'?)";
  } else {
    std::string list;
    for (const std::string& c : candidates) list += (list.empty() ? "" : ", ") + c;
    what += path_.empty() ? " (known top-level keys: " + list + ")"
                          : " (known keys of [" + path_ + "]: " + list + ")";
  }
  throw core::InputError(ctx_->file, line_of_node(*worst), key_path(worst_key), what);
}

}  // namespace tumble::config
