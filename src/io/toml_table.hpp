#pragma once
// Strict typed access to a TOML table: every error names `file:line key.path`,
// and keys nobody asked for are errors too (typos must not be ignored silently).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace macchia::io {

class TomlTable {
public:
  TomlTable(const toml::table& table, std::string keyPath, std::shared_ptr<const std::string> file);

  bool has(std::string_view key) const;
  bool isTable(std::string_view key) const; // present and a table
  const std::string& keyPath() const { return path_; }
  std::string where(std::string_view key) const; // "scene.toml:14 frame.cell_m"
  std::string whereTable() const;
  // The source a key's value was parsed from: the scene file's path, or a
  // preset's ("preset mediterranean"); empty when the key is absent.
  std::string sourceOf(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;

  std::optional<double> optNumber(std::string_view key);
  double number(std::string_view key); // required
  double number(std::string_view key, double fallback) { return optNumber(key).value_or(fallback); }
  std::optional<std::int64_t> optInteger(std::string_view key);
  std::int64_t integer(std::string_view key, std::int64_t fallback) {
    return optInteger(key).value_or(fallback);
  }
  std::optional<bool> optBool(std::string_view key);
  bool boolean(std::string_view key, bool fallback) { return optBool(key).value_or(fallback); }
  std::optional<std::string> optString(std::string_view key);
  std::string string(std::string_view key); // required
  std::string string(std::string_view key, const std::string& fallback) {
    return optString(key).value_or(fallback);
  }
  // A string that must be one of `choices`.
  std::string choice(std::string_view key, const std::vector<std::string>& choices,
                     const std::string& fallback);
  // An array of numbers; `count` > 0 demands exactly that many.
  std::optional<std::vector<double>> optNumbers(std::string_view key, std::size_t count = 0);
  // A string or an array of strings.
  std::optional<std::vector<std::string>> optStrings(std::string_view key);
  std::optional<TomlTable> optTable(std::string_view key);
  // An array of tables ([[key]]); empty when absent.
  std::vector<TomlTable> tables(std::string_view key);
  // Sub-tables of a table, in file order: [species.pine], [species.oak], ...
  std::vector<std::pair<std::string, TomlTable>> namedTables(std::string_view key);

  // This table's keys, in key order.
  std::vector<std::string> keys() const;

  // Throws for the first key of this table that no getter asked for.
  void finish() const;

  // Numeric checks with scene-key messages.
  void requirePositive(std::string_view key, double v) const;
  void requireRange(std::string_view key, double v, double lo, double hi) const;

private:
  const toml::node* get(std::string_view key);
  std::string lineOf(const toml::source_region& r) const;
  const toml::table* table_;
  std::string path_;
  std::shared_ptr<const std::string> file_;
  std::set<std::string, std::less<>> used_;
};

} // namespace macchia::io

namespace macchia::io {

// Parses a file into a root table; syntax errors become InputErrors with file:line.
// Only a regular file of at most 16 MiB is read, nested at most 64 deep.
toml::table parseTomlFile(const std::string& path);

} // namespace macchia::io
