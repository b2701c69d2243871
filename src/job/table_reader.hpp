#pragma once
// Reads the keys of one TOML table with their types, collecting every problem as a located diagnostic.
// Internal to the job module (toml++ stays inside it).

#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "helicam/core/error.hpp"

namespace helicam::job {

class TableReader {
 public:
  /// `name` is the table's dotted name in diagnostics ("design", "parts").
  TableReader(const toml::table& table, std::string name, std::string_view text, std::string source);

  /// Reports every key not in `known` as unknown, listing the allowed ones.
  void reject_unknown(const std::vector<std::string>& known);
  /// The integer at `key`, empty when absent or malformed (then reported and marked failed).
  std::optional<int> integer(const char* key, const char* what);
  /// The number (integer or float) at `key`, empty when absent or malformed.
  std::optional<double> number(const char* key, const char* what);
  /// The boolean at `key`, empty when absent or malformed.
  std::optional<bool> boolean(const char* key, const char* what);
  /// A string at `key`, empty when absent or not a string.
  std::optional<std::string> text(const char* key, const char* what);
  /// The string at `key`, which must be one of `allowed`; empty when absent or malformed.
  std::optional<std::string> choice(const char* key, const std::vector<std::string>& allowed);

  /// A problem a validator found for `d.key` (a key of this table, without the table name): adds the file,
  /// the line and column of the key (or of the table when the key is absent), and the value as written.
  core::Diagnostic locate(core::Diagnostic d) const;
  /// Whether reading `key` failed; a validator's verdict on its stand-in value is then noise.
  bool failed(const std::string& key) const { return failed_.contains(key); }
  /// Validator problems located and appended, except those on keys that already failed to read.
  void add_located(const std::vector<core::Diagnostic>& problems);
  std::vector<core::Diagnostic>& problems() { return problems_; }
  /// Reports a problem with the value at `key` of this table (which must be present).
  void reject(const char* key, std::string message);
  /// Reports a missing required key at the table's line.
  void require(const char* key, const char* what);
  const std::string& name() const { return name_; }

 private:
  void problem(const std::string& key, const toml::node& node, std::string message);
  std::string as_written(const toml::node& node) const;

  const toml::table& table_;
  std::string name_;
  std::string_view text_;
  std::string source_;
  std::vector<core::Diagnostic> problems_;
  std::set<std::string> failed_;
};

}  // namespace helicam::job
