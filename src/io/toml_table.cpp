#include "io/toml_table.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace macchia::io {

namespace {
std::string typeName(const toml::node& n) {
  switch (n.type()) {
  case toml::node_type::string:
    return "a string";
  case toml::node_type::integer:
    return "an integer";
  case toml::node_type::floating_point:
    return "a number";
  case toml::node_type::boolean:
    return "a boolean";
  case toml::node_type::array:
    return "an array";
  case toml::node_type::table:
    return "a table";
  default:
    return "a date/time";
  }
}
std::string num(double v) {
  return shownNumber(v);
}
std::string shown(const toml::node& n) {
  std::ostringstream s;
  if (n.is_table()) return "a table";
  n.visit([&s](auto&& v) { s << v; });
  std::string v = s.str();
  if (v.size() > 60) v = v.substr(0, 57) + "...";
  return typeName(n) + " (" + v + ")";
}
} // namespace

TomlTable::TomlTable(const toml::table& table, std::string keyPath,
                     std::shared_ptr<const std::string> file)
    : table_(&table)
    , path_(std::move(keyPath))
    , file_(std::move(file)) {}

std::string TomlTable::lineOf(const toml::source_region& r) const {
  // A key from a preset says so ("preset mediterranean:12"); the file's own say its name.
  const std::string& f = r.path && !r.path->empty() ? *r.path : *file_;
  return f + (r.begin.line ? ":" + std::to_string(r.begin.line) : std::string());
}

std::string TomlTable::where(std::string_view key) const {
  const toml::node* n = table_->get(key);
  const std::string full = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  return lineOf(n ? n->source() : table_->source()) + " " + full;
}

std::string TomlTable::sourceOf(std::string_view key) const {
  const toml::node* n = table_->get(key);
  return n && n->source().path ? *n->source().path : std::string();
}

std::string TomlTable::whereTable() const {
  return lineOf(table_->source()) + " " + (path_.empty() ? std::string("(top level)") : path_);
}

void TomlTable::fail(std::string_view key, const std::string& message) const {
  throw InputError(where(key) + ": " + message);
}

bool TomlTable::has(std::string_view key) const {
  return table_->contains(key);
}

bool TomlTable::isTable(std::string_view key) const {
  const toml::node* n = table_->get(key);
  return n && n->is_table();
}

const toml::node* TomlTable::get(std::string_view key) {
  used_.insert(std::string(key));
  return table_->get(key);
}

std::optional<double> TomlTable::optNumber(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) {
    // TOML has inf and nan literals; no scene number means either.
    if (!std::isfinite(*v)) fail(key, "expected a finite number, got " + num(*v));
    return *v;
  }
  fail(key, "expected a number, got " + shown(*n));
}

double TomlTable::number(std::string_view key) {
  if (auto v = optNumber(key)) return *v;
  throw InputError(whereTable() + ": missing key '" + std::string(key) + "' (a number)");
}

std::optional<std::int64_t> TomlTable::optInteger(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (n->is_integer()) return *n->value<std::int64_t>();
  fail(key, "expected an integer, got " + shown(*n));
}

std::optional<bool> TomlTable::optBool(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (n->is_boolean()) return *n->value<bool>();
  fail(key, "expected true or false, got " + shown(*n));
}

std::optional<std::string> TomlTable::optString(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (n->is_string()) return *n->value<std::string>();
  fail(key, "expected a string, got " + shown(*n));
}

std::string TomlTable::string(std::string_view key) {
  if (auto v = optString(key)) return *v;
  throw InputError(whereTable() + ": missing key '" + std::string(key) + "' (a string)");
}

std::string TomlTable::choice(std::string_view key, const std::vector<std::string>& choices,
                              const std::string& fallback) {
  auto v = optString(key);
  if (!v) return fallback;
  for (const auto& c : choices)
    if (c == *v) return *v;
  std::string list;
  for (const auto& c : choices)
    list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
  fail(key, "expected one of " + list + ", got \"" + *v + "\"");
}

std::optional<std::vector<double>> TomlTable::optNumbers(std::string_view key, std::size_t count) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  const std::string want = count ? "an array of " + std::to_string(count) + " numbers"
                                 : std::string("an array of numbers");
  if (!a) fail(key, "expected " + want + ", got " + shown(*n));
  std::vector<double> out;
  for (const toml::node& e : *a) {
    auto v = e.value<double>();
    if (!v || !(e.is_integer() || e.is_floating_point()))
      fail(key, "expected " + want + ", got an element that is " + shown(e));
    if (!std::isfinite(*v)) fail(key, "expected finite numbers, got " + num(*v));
    out.push_back(*v);
  }
  if (count && out.size() != count)
    fail(key, "expected " + want + ", got " + std::to_string(out.size()));
  return out;
}

std::optional<std::vector<std::string>> TomlTable::optStrings(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (n->is_string()) return std::vector<std::string>{*n->value<std::string>()};
  const toml::array* a = n->as_array();
  if (!a) fail(key, "expected a string or an array of strings, got " + shown(*n));
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    if (!e.is_string())
      fail(key, "expected an array of strings, got an element that is " + shown(e));
    out.push_back(*e.value<std::string>());
  }
  if (out.empty()) fail(key, "expected at least one string");
  return out;
}

std::optional<TomlTable> TomlTable::optTable(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const toml::table* t = n->as_table();
  if (!t) fail(key, "expected a table, got " + shown(*n));
  return TomlTable(*t, path_.empty() ? std::string(key) : path_ + "." + std::string(key), file_);
}

std::vector<TomlTable> TomlTable::tables(std::string_view key) {
  const toml::node* n = get(key);
  std::vector<TomlTable> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) fail(key, "expected an array of tables ([[" + std::string(key) + "]]), got " + shown(*n));
  std::size_t i = 0;
  for (const toml::node& e : *a) {
    const toml::table* t = e.as_table();
    if (!t) fail(key, "expected an array of tables, got an element that is " + shown(e));
    out.emplace_back(*t,
                     (path_.empty() ? std::string(key) : path_ + "." + std::string(key)) + "[" +
                         std::to_string(i++) + "]",
                     file_);
  }
  return out;
}

std::vector<std::pair<std::string, TomlTable>> TomlTable::namedTables(std::string_view key) {
  std::vector<std::pair<std::string, TomlTable>> out;
  auto outer = optTable(key);
  if (!outer) return out;
  for (auto&& [k, v] : *outer->table_) {
    const std::string name(k.str());
    if (!v.is_table()) outer->fail(name, "expected a table, got " + shown(v));
    outer->used_.insert(name);
    out.emplace_back(name, TomlTable(*v.as_table(), outer->path_ + "." + name, file_));
  }
  // toml++ iterates in key order; keep the file's order, which users read as priority.
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const auto& ra = a.second.table_->source().begin;
    const auto& rb = b.second.table_->source().begin;
    return ra.line != rb.line ? ra.line < rb.line : ra.column < rb.column;
  });
  return out;
}

std::vector<std::string> TomlTable::keys() const {
  std::vector<std::string> out;
  for (auto&& [k, v] : *table_)
    out.emplace_back(k.str());
  return out;
}

void TomlTable::finish() const {
  for (auto&& [k, v] : *table_) {
    if (!used_.count(k.str())) {
      const std::string full =
          path_.empty() ? std::string(k.str()) : path_ + "." + std::string(k.str());
      throw InputError(lineOf(k.source()) + " " + full + ": unknown key");
    }
  }
}

void TomlTable::requirePositive(std::string_view key, double v) const {
  if (!(v > 0)) fail(key, "expected a number > 0, got " + num(v));
}

void TomlTable::requireRange(std::string_view key, double v, double lo, double hi) const {
  if (!(v >= lo && v <= hi))
    fail(key, "expected a number in " + num(lo) + ".." + num(hi) + ", got " + num(v));
}

namespace {
// toml++ parses nested arrays and inline tables recursively: a stranger's file
// nested thousands deep would exhaust the stack. Brackets and braces outside
// strings and comments are counted first (a scene nests three or four deep).
void checkNesting(const std::string& text, const std::string& path) {
  constexpr int kMaxDepth = 64;
  int depth = 0, line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '#') { // a comment, to the end of the line
      while (i + 1 < text.size() && text[i + 1] != '\n')
        ++i;
    } else if (c == '"' || c == '\'') { // a string, multi-line ones (three quotes) too
      const std::string triple(3, c);
      const bool multi = text.compare(i, 3, triple) == 0;
      std::size_t j = multi ? text.find(triple, i + 3) : i + 1;
      if (!multi)
        while (j < text.size() && text[j] != c && text[j] != '\n')
          j += (c == '"' && text[j] == '\\') ? 2 : 1;
      if (j == std::string::npos || j >= text.size()) return; // the parser reports it
      line +=
          int(std::count(text.begin() + std::ptrdiff_t(i), text.begin() + std::ptrdiff_t(j), '\n'));
      i = j + (multi ? 2 : 0);
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth)
        throw InputError(path + ":" + std::to_string(line) +
                         ": arrays or inline tables nested deeper than " +
                         std::to_string(kMaxDepth) + " levels");
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
}
} // namespace

toml::table parseTomlFile(const std::string& path) {
  const std::string text = geo::readRegularFile(path, 16u << 20, "scene");
  checkNesting(text, path);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
}

} // namespace macchia::io
