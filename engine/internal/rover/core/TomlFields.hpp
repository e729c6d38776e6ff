#pragma once
/// \file TomlFields.hpp
/// Typed reading of the fields of a TOML input file (soil files, rover files)
/// with the project's error convention: every fault is a rover::InputError
/// naming the file, the 1-based line and the field (dotted, "wheels.radius"),
/// so a bad file stops the program with one line and exit status 2.
///
/// Lines reported:
///   - a value of the wrong type, an unknown key, a failed require(): the
///     line of the value;
///   - a missing required key: the line of its table (`table_line`; 1 for
///     the root table);
///   - a missing required table: line 1.
///
/// toml++ types appear in this interface, so it lives in engine/internal/
/// (target rover_toml_fields, not installed) and is included only from the
/// sources of the engine's readers; other modules read input files through
/// the engine's loaders (loadSoil, loadRover, ...).
///
/// Cost: each call is one hash lookup in the table; nothing is cached.

#include <set>
#include <string>
#include <string_view>
#include <toml++/toml.h>

namespace rover {

/// Parses TOML text. A syntax error is InputError(source, line of the error,
/// "", "TOML syntax error: <toml++'s description>").
toml::table parseTomlText(std::string_view text, const std::string& source);

/// The 1-based line where a node's value starts.
int tomlLine(const toml::node& node);

/// The line of the value of `field` ("key" of the root table or
/// "table.key"), or 1 when it is absent: for validation errors found after
/// the fields were read (the validator knows the field, not the line).
int tomlLineOfField(const toml::table& root, const std::string& field);

/// The reader of one file; `source` (the file name) goes into every error.
/// `prefix` arguments are the dotted path of the table being read ("" for
/// the root, "wheels." for [wheels]); the error's field is prefix + key.
class TomlFields {
 public:
  explicit TomlFields(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  /// The sub-table `key` of `parent`. Absent: nullptr, or when `required`
  /// InputError(source, 1, key, "missing table [key] (required)"). Not a
  /// table: InputError at the value's line, "expected a table [key]".
  const toml::table* table(const toml::table& parent, const char* key, bool required) const;

  /// table(), then rejectUnknown() of its keys against `known` (prefix
  /// "key."); `line` is set to the table's line when the table is present
  /// (left unchanged otherwise), for the missing-key errors of its fields.
  const toml::table* section(const toml::table& parent, const char* key, bool required,
                             const std::set<std::string>& known, int& line) const;

  /// A number: a TOML float, or an integer (converted to double). Absent:
  /// `fallback`, or when `required` InputError(source, table_line, field,
  /// "missing (required)"). Another type: "expected a number". inf and nan
  /// are returned as written (see finiteNumber()).
  double number(const toml::table& t, const std::string& prefix, const char* key, bool required, double fallback,
                int table_line) const;
  /// number(), and InputError "must be finite" at the value's line for inf
  /// or nan.
  double finiteNumber(const toml::table& t, const std::string& prefix, const char* key, bool required,
                      double fallback, int table_line) const;

  /// A string; absent and optional: "". Errors as number(), "expected a string".
  std::string text(const toml::table& t, const std::string& prefix, const char* key, bool required,
                   int table_line) const;

  /// A boolean; absent: `fallback`. Another type: "expected true or false".
  bool boolean(const toml::table& t, const std::string& prefix, const char* key, bool fallback) const;

  /// Checks a value already read: when !ok, InputError(source, line of the
  /// value (1 when absent), prefix + key, problem).
  void require(bool ok, const toml::table& t, const std::string& prefix, const char* key,
               const std::string& problem) const;

  /// InputError "unknown key" at the first key of `t` not in `known` (a
  /// misspelt key would otherwise silently take a default).
  void rejectUnknown(const toml::table& t, const std::string& prefix, const std::set<std::string>& known) const;

 private:
  std::string source_;
};

}  // namespace rover
