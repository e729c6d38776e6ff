#pragma once
/// \file Parameters.hpp
/// The parameters of a study: declared with a default, a unit and a meaning,
/// then overridden from a TOML config file (--config) and from the command
/// line (--set key=value), in that order (later wins).
///
/// Types and their text forms (--set, and strings in a config file):
///   number   "0.175"             TOML: 0.175 or 1
///   integer  "42"                TOML: 42
///   text     "wong-reece"        TOML: "wong-reece"
///   numbers  "0.1,0.5,0.9"       TOML: [0.1, 0.5, 0.9] or "0.1,0.5,0.9"
///   texts    "A,B"               TOML: ["A", "B"] or "A,B"
/// Lists are never empty. Config tables flatten to dotted names
/// ([wheel] radius = 0.2 sets "wheel.radius").
///
/// Every error is an InputError naming where the bad value came from (the
/// config file and line, or the --set argument) and the parameter, so the
/// runner can stop with exit status 2 before writing anything. Numbers must
/// be finite ("inf", "nan", TOML inf/nan: "must be finite"), whatever the
/// declared bounds.

#include <deque>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>  // the full header only where JSON is built or read (build time, issue 18)
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace rover::study {

enum class ParamType { Number, Integer, Text, Numbers, Texts };
const char* toString(ParamType type);

using ParamValue = std::variant<double, long long, std::string, std::vector<double>, std::vector<std::string>>;

/// One declared parameter, its current value and where that value came from.
/// The constraint setters return *this for chaining at declaration.
class ParamSpec {
 public:
  ParamSpec(std::string name, ParamType type, ParamValue value, std::string unit, std::string meaning);

  /// value >= x (every element of a list).
  ParamSpec& atLeast(double x);
  /// value > x.
  ParamSpec& above(double x);
  /// value <= x.
  ParamSpec& atMost(double x);
  /// value < x.
  ParamSpec& below(double x);
  /// A text (or every element of texts) must be one of `choices`.
  ParamSpec& oneOf(std::vector<std::string> choices);

  const std::string& name() const { return name_; }
  ParamType type() const { return type_; }
  const ParamValue& value() const { return value_; }
  const ParamValue& defaultValue() const { return default_; }
  const std::string& unit() const { return unit_; }
  const std::string& meaning() const { return meaning_; }
  /// "default", "--set", or "file:line".
  const std::string& origin() const { return origin_; }
  /// The constraints in words ("> 0, <= 1", "one of: a, b"); empty if none.
  std::string constraints() const;
  /// True for a numeric parameter (number, integer, numbers) with both a
  /// lower and an upper bound. The study runner requires it of every numeric
  /// parameter: an absurd value (1e308, 1e-320) must stop at the command line,
  /// not as a solver failure minutes later.
  bool bounded() const { return min_.has_value() && max_.has_value(); }
  bool numeric() const { return type_ == ParamType::Number || type_ == ParamType::Integer || type_ == ParamType::Numbers; }

 private:
  friend class Parameters;
  void check() const;  // throws InputError naming origin_ and name_
  std::string name_;
  ParamType type_;
  ParamValue value_, default_;
  std::string unit_, meaning_, origin_ = "default";
  std::string origin_file_;
  int origin_line_ = 0;
  std::optional<double> min_, max_;
  bool min_strict_ = false, max_strict_ = false;
  std::vector<std::string> choices_;
};

/// The text form of a value (numbers with round-trip precision, lists
/// comma-separated).
std::string formatValue(const ParamValue& value);

class Parameters {
 public:
  /// Declaration. Names: letters, digits, '_', '.', '-'; unique. Throws
  /// rover::Error on a bad or repeated name (a programming error).
  ParamSpec& addNumber(std::string name, double value, std::string unit, std::string meaning);
  ParamSpec& addInteger(std::string name, long long value, std::string unit, std::string meaning);
  ParamSpec& addText(std::string name, std::string value, std::string unit, std::string meaning);
  ParamSpec& addNumbers(std::string name, std::vector<double> value, std::string unit, std::string meaning);
  ParamSpec& addTexts(std::string name, std::vector<std::string> value, std::string unit, std::string meaning);

  /// Typed access; throws rover::Error for an undeclared name or another type.
  double number(std::string_view name) const;
  long long integer(std::string_view name) const;
  const std::string& text(std::string_view name) const;
  const std::vector<double>& numbers(std::string_view name) const;
  const std::vector<std::string>& texts(std::string_view name) const;

  bool has(std::string_view name) const;
  const ParamSpec& spec(std::string_view name) const;
  const std::deque<ParamSpec>& specs() const { return specs_; }

  /// Applies one "key=value" from the command line. InputError on a missing
  /// '=', an unknown key or a value that does not parse.
  void set(std::string_view assignment);
  /// Applies a TOML config file; InputError(file, line, key, ...) on a syntax
  /// error, an unknown key or a value of the wrong type.
  void loadConfig(const std::filesystem::path& path);
  /// Same, from text; `source` names it in messages.
  void loadConfigText(std::string_view toml_text, const std::string& source);
  /// Checks every constraint; InputError naming the value's origin.
  void validate() const;

  /// {"name": value, ...} in declaration order, numbers as JSON numbers
  /// (round-trip), lists as arrays.
  nlohmann::ordered_json toJson() const;
  /// Applies values saved by toJson() (every key must be declared, with the
  /// right type). `source` names the file in messages.
  void fromJson(const nlohmann::json& j, const std::string& source);
  /// One line per parameter, "name=value", in declaration order: what the
  /// results depend on (folded into the sweep fingerprint).
  std::string canonical() const;
  /// The --list-params table: name, type, default, unit, meaning, constraints
  /// (and the current value when it differs from the default).
  void printList(std::ostream& out) const;

 private:
  ParamSpec& add(ParamSpec spec);
  ParamSpec& find(std::string_view name, const std::string& origin_file, int line, const std::string& origin);
  const ParamSpec& get(std::string_view name, ParamType type) const;
  std::deque<ParamSpec> specs_;  // deque: references returned by add*() stay valid
};

}  // namespace rover::study
