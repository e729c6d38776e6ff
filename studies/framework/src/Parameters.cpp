#include "rover/studies/Parameters.hpp"

#include <nlohmann/json.hpp>

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::study {

const char* toString(ParamType type) {
  switch (type) {
    case ParamType::Number:
      return "number";
    case ParamType::Integer:
      return "integer";
    case ParamType::Text:
      return "text";
    case ParamType::Numbers:
      return "numbers";
    case ParamType::Texts:
      return "texts";
  }
  return "?";
}

namespace {
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> splitList(std::string_view text) {
  std::vector<std::string_view> items;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = text.find(',', pos);
    items.push_back(trim(text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos)));
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return items;
}

/// Where a value comes from, for messages.
struct Origin {
  std::string file;  // config file, or "--set"
  int line = 0;
  std::string label() const { return line > 0 ? file + ":" + std::to_string(line) : file; }
};

[[noreturn]] void fail(const Origin& o, const std::string& name, const std::string& problem) {
  throw InputError(o.file, o.line, name, problem);
}

double parseNumberField(std::string_view item, const Origin& o, const std::string& name) {
  double v = 0;
  if (parseNumber(item, v)) return v;
  // parseNumber refuses inf and nan as it refuses "x"; say which it was.
  std::string_view t = item;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) t.remove_prefix(1);
  std::string lower(t);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string shown(1, '\'');
  shown.append(item).append(1, '\'');
  if (lower == "inf" || lower == "infinity" || lower == "nan") fail(o, name, shown + ": must be finite");
  fail(o, name, shown + " is not a finite number");
}

/// Parses the text form of a value of `type`.
ParamValue parseText(ParamType type, std::string_view raw, const Origin& o, const std::string& name) {
  const std::string_view text = trim(raw);
  switch (type) {
    case ParamType::Number:
      return parseNumberField(text, o, name);
    case ParamType::Integer: {
      std::string_view t = text;
      if (!t.empty() && t.front() == '+') t.remove_prefix(1);
      long long v = 0;
      auto res = std::from_chars(t.data(), t.data() + t.size(), v);
      if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size())
        fail(o, name, "'" + std::string(text) + "' is not an integer");
      return v;
    }
    case ParamType::Text:
      return std::string(text);
    case ParamType::Numbers: {
      std::vector<double> v;
      for (auto item : splitList(text)) {
        if (item.empty()) fail(o, name, "empty entry in the list '" + std::string(text) + "'");
        v.push_back(parseNumberField(item, o, name));
      }
      return v;
    }
    case ParamType::Texts: {
      std::vector<std::string> v;
      for (auto item : splitList(text)) {
        if (item.empty()) fail(o, name, "empty entry in the list '" + std::string(text) + "'");
        v.emplace_back(item);
      }
      return v;
    }
  }
  fail(o, name, "unsupported type");
}

bool validName(std::string_view n) {
  if (n.empty() || !std::isalpha(static_cast<unsigned char>(n.front()))) return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
  });
}
}  // namespace

std::string formatValue(const ParamValue& value) {
  struct V {
    std::string operator()(double x) const { return formatNumber(x); }
    std::string operator()(long long x) const { return std::to_string(x); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const std::vector<double>& v) const {
      std::string s;
      for (std::size_t k = 0; k < v.size(); ++k) {
        if (k) s += ',';
        s += formatNumber(v[k]);
      }
      return s;
    }
    std::string operator()(const std::vector<std::string>& v) const {
      std::string s;
      for (std::size_t k = 0; k < v.size(); ++k) {
        if (k) s += ',';
        s += v[k];
      }
      return s;
    }
  };
  return std::visit(V{}, value);
}

ParamSpec::ParamSpec(std::string name, ParamType type, ParamValue value, std::string unit, std::string meaning)
    : name_(std::move(name)),
      type_(type),
      value_(value),
      default_(std::move(value)),
      unit_(std::move(unit)),
      meaning_(std::move(meaning)) {}

ParamSpec& ParamSpec::atLeast(double x) {
  min_ = x;
  min_strict_ = false;
  return *this;
}
ParamSpec& ParamSpec::above(double x) {
  min_ = x;
  min_strict_ = true;
  return *this;
}
ParamSpec& ParamSpec::atMost(double x) {
  max_ = x;
  max_strict_ = false;
  return *this;
}
ParamSpec& ParamSpec::below(double x) {
  max_ = x;
  max_strict_ = true;
  return *this;
}
ParamSpec& ParamSpec::oneOf(std::vector<std::string> choices) {
  choices_ = std::move(choices);
  return *this;
}

std::string ParamSpec::constraints() const {
  std::string s;
  if (min_) s.append(min_strict_ ? "> " : ">= ").append(formatNumber(*min_));
  if (max_) s.append(s.empty() ? "" : ", ").append(max_strict_ ? "< " : "<= ").append(formatNumber(*max_));
  if (!choices_.empty()) {
    s.append(s.empty() ? "one of: " : ", one of: ");
    for (std::size_t k = 0; k < choices_.size(); ++k) s.append(k ? ", " : "").append(choices_[k]);
  }
  return s;
}

void ParamSpec::check() const {
  const Origin o{origin_file_, origin_line_};
  const std::string where = origin_ == "default" ? " (the default)" : "";
  auto checkNumber = [&](double x) {
    // Always, bounds or not: a non-finite value reaching a model fails late
    // with a solver message instead of naming the parameter.
    if (!std::isfinite(x)) fail(o, name_, formatNumber(x) + ": must be finite" + where);
    if ((min_ && (min_strict_ ? !(x > *min_) : !(x >= *min_))) ||
        (max_ && (max_strict_ ? !(x < *max_) : !(x <= *max_))))
      fail(o, name_, formatNumber(x) + " is out of range: must be " + constraints() + where);
  };
  auto checkText = [&](const std::string& t) {
    if (!choices_.empty() && std::find(choices_.begin(), choices_.end(), t) == choices_.end())
      fail(o, name_, "'" + t + "' is not " + constraints() + where);
  };
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
          checkNumber(v);
        else if constexpr (std::is_same_v<T, long long>)
          checkNumber(static_cast<double>(v));
        else if constexpr (std::is_same_v<T, std::string>)
          checkText(v);
        else if constexpr (std::is_same_v<T, std::vector<double>>) {
          if (v.empty()) fail(o, name_, "the list is empty");
          for (double x : v) checkNumber(x);
        } else {
          if (v.empty()) fail(o, name_, "the list is empty");
          for (const auto& t : v) checkText(t);
          // A choice named twice would run the same points twice (and show
          // them twice in the report): a typo, not a request.
          for (auto it = v.begin(); !choices_.empty() && it != v.end(); ++it)
            if (std::find(v.begin(), it, *it) != it) fail(o, name_, "'" + *it + "' is given twice" + where);
        }
      },
      value_);
}

ParamSpec& Parameters::add(ParamSpec spec) {
  if (!validName(spec.name())) throw Error("study parameter name '" + spec.name() + "' is not valid");
  if (has(spec.name())) throw Error("study parameter '" + spec.name() + "' declared twice");
  specs_.push_back(std::move(spec));
  return specs_.back();
}

ParamSpec& Parameters::addNumber(std::string name, double value, std::string unit, std::string meaning) {
  return add(ParamSpec(std::move(name), ParamType::Number, value, std::move(unit), std::move(meaning)));
}
ParamSpec& Parameters::addInteger(std::string name, long long value, std::string unit, std::string meaning) {
  return add(ParamSpec(std::move(name), ParamType::Integer, value, std::move(unit), std::move(meaning)));
}
ParamSpec& Parameters::addText(std::string name, std::string value, std::string unit, std::string meaning) {
  return add(ParamSpec(std::move(name), ParamType::Text, std::move(value), std::move(unit), std::move(meaning)));
}
ParamSpec& Parameters::addNumbers(std::string name, std::vector<double> value, std::string unit, std::string meaning) {
  return add(ParamSpec(std::move(name), ParamType::Numbers, std::move(value), std::move(unit), std::move(meaning)));
}
ParamSpec& Parameters::addTexts(std::string name, std::vector<std::string> value, std::string unit,
                                std::string meaning) {
  return add(ParamSpec(std::move(name), ParamType::Texts, std::move(value), std::move(unit), std::move(meaning)));
}

bool Parameters::has(std::string_view name) const {
  return std::any_of(specs_.begin(), specs_.end(), [&](const ParamSpec& s) { return s.name() == name; });
}

const ParamSpec& Parameters::spec(std::string_view name) const {
  for (const auto& s : specs_)
    if (s.name() == name) return s;
  throw Error("study has no parameter '" + std::string(name) + "'");
}

const ParamSpec& Parameters::get(std::string_view name, ParamType type) const {
  const ParamSpec& s = spec(name);
  if (s.type() != type)
    throw Error("study parameter '" + std::string(name) + "' is a " + toString(s.type()) + ", not a " + toString(type));
  return s;
}

double Parameters::number(std::string_view name) const {
  return std::get<double>(get(name, ParamType::Number).value());
}
long long Parameters::integer(std::string_view name) const {
  return std::get<long long>(get(name, ParamType::Integer).value());
}
const std::string& Parameters::text(std::string_view name) const {
  return std::get<std::string>(get(name, ParamType::Text).value());
}
const std::vector<double>& Parameters::numbers(std::string_view name) const {
  return std::get<std::vector<double>>(get(name, ParamType::Numbers).value());
}
const std::vector<std::string>& Parameters::texts(std::string_view name) const {
  return std::get<std::vector<std::string>>(get(name, ParamType::Texts).value());
}

ParamSpec& Parameters::find(std::string_view name, const std::string& origin_file, int line,
                            const std::string& origin) {
  for (auto& s : specs_)
    if (s.name() == name) {
      s.origin_file_ = origin_file;
      s.origin_line_ = line;
      s.origin_ = origin;
      return s;
    }
  throw InputError(origin_file, line, std::string(name), "unknown parameter (see --list-params)");
}

void Parameters::set(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos) throw InputError("--set '" + std::string(assignment) + "': expected key=value");
  const std::string key(trim(assignment.substr(0, eq)));
  if (key.empty()) throw InputError("--set '" + std::string(assignment) + "': the key is empty");
  ParamSpec& s = find(key, "--set", 0, "--set");
  s.value_ = parseText(s.type(), assignment.substr(eq + 1), Origin{"--set", 0}, key);
}

void Parameters::loadConfig(const std::filesystem::path& path) { loadConfigText(readTextFile(path), path.string()); }

namespace {
double tomlNumber(const toml::node& n, const Origin& o, const std::string& name) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) {
    if (!std::isfinite(f->get())) fail(o, name, formatNumber(f->get()) + ": must be finite");
    return f->get();
  }
  fail(o, name, "expected a number");
}

ParamValue tomlValue(ParamType type, const toml::node& n, const Origin& o, const std::string& name) {
  if (const auto* str = n.as_string(); str && type != ParamType::Text) return parseText(type, str->get(), o, name);
  switch (type) {
    case ParamType::Number:
      return tomlNumber(n, o, name);
    case ParamType::Integer:
      if (const auto* i = n.as_integer()) return static_cast<long long>(i->get());
      fail(o, name, "expected an integer");
    case ParamType::Text:
      if (const auto* t = n.as_string()) return std::string(t->get());
      fail(o, name, "expected a string");
    case ParamType::Numbers: {
      const auto* arr = n.as_array();
      if (!arr) fail(o, name, "expected an array of numbers (or a string \"a,b,c\")");
      std::vector<double> v;
      for (const auto& e : *arr) v.push_back(tomlNumber(e, o, name));
      if (v.empty()) fail(o, name, "the list is empty");
      return v;
    }
    case ParamType::Texts: {
      const auto* arr = n.as_array();
      if (!arr) fail(o, name, "expected an array of strings (or a string \"a,b\")");
      std::vector<std::string> v;
      for (const auto& e : *arr) {
        const auto* t = e.as_string();
        if (!t) fail(o, name, "expected an array of strings");
        v.emplace_back(t->get());
      }
      if (v.empty()) fail(o, name, "the list is empty");
      return v;
    }
  }
  fail(o, name, "unsupported type");
}
}  // namespace

void Parameters::loadConfigText(std::string_view toml_text, const std::string& source) {
  toml::table table;
  try {
    table = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source, static_cast<int>(e.source().begin.line), "", std::string(e.description()));
  }
  // Parse every value first, apply only when all are good: a bad file
  // changes nothing.
  std::vector<std::pair<ParamSpec*, std::pair<ParamValue, Origin>>> pending;
  std::function<void(const toml::table&, const std::string&)> walk = [&](const toml::table& t,
                                                                         const std::string& prefix) {
    for (auto&& [key, node] : t) {
      const std::string name = prefix + std::string(key.str());
      const int line = static_cast<int>(node.source().begin.line);
      if (const toml::table* sub = node.as_table()) {
        walk(*sub, name + ".");
        continue;
      }
      auto it = std::find_if(specs_.begin(), specs_.end(), [&](const ParamSpec& s) { return s.name() == name; });
      if (it == specs_.end()) throw InputError(source, line, name, "unknown parameter (see --list-params)");
      const Origin o{source, line};
      pending.push_back({&*it, {tomlValue(it->type(), node, o, name), o}});
    }
  };
  walk(table, "");
  for (auto& [spec, vo] : pending) {
    spec->value_ = std::move(vo.first);
    spec->origin_file_ = vo.second.file;
    spec->origin_line_ = vo.second.line;
    spec->origin_ = vo.second.label();
  }
}

void Parameters::validate() const {
  for (const auto& s : specs_) s.check();
}

nlohmann::ordered_json Parameters::toJson() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& s : specs_) std::visit([&](const auto& v) { j[s.name()] = v; }, s.value());
  return j;
}

void Parameters::fromJson(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source, 0, "parameters", "expected an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    auto sit = std::find_if(specs_.begin(), specs_.end(), [&](const ParamSpec& s) { return s.name() == it.key(); });
    if (sit == specs_.end()) throw InputError(source, 0, it.key(), "unknown parameter");
    const auto& v = it.value();
    auto bad = [&]() { throw InputError(source, 0, it.key(), std::string("expected a ") + toString(sit->type())); };
    ParamValue value;
    switch (sit->type()) {
      case ParamType::Number:
        if (!v.is_number()) bad();
        value = v.get<double>();
        break;
      case ParamType::Integer:
        if (!v.is_number_integer()) bad();
        value = v.get<long long>();
        break;
      case ParamType::Text:
        if (!v.is_string()) bad();
        value = v.get<std::string>();
        break;
      case ParamType::Numbers: {
        if (!v.is_array()) bad();
        std::vector<double> xs;
        for (const auto& e : v) {
          if (!e.is_number()) bad();
          xs.push_back(e.get<double>());
        }
        value = std::move(xs);
        break;
      }
      case ParamType::Texts: {
        if (!v.is_array()) bad();
        std::vector<std::string> ts;
        for (const auto& e : v) {
          if (!e.is_string()) bad();
          ts.push_back(e.get<std::string>());
        }
        value = std::move(ts);
        break;
      }
    }
    sit->value_ = std::move(value);
    sit->origin_file_ = source;
    sit->origin_line_ = 0;
    sit->origin_ = source;
  }
}

std::string Parameters::canonical() const {
  std::string s;
  for (const auto& p : specs_) s += p.name() + "=" + formatValue(p.value()) + "\n";
  return s;
}

void Parameters::printList(std::ostream& out) const {
  std::size_t wn = 9, wt = 4, wd = 7, wu = 4;
  for (const auto& s : specs_) {
    wn = std::max(wn, s.name().size());
    wt = std::max(wt, std::string(toString(s.type())).size());
    wd = std::max(wd, std::min<std::size_t>(formatValue(s.defaultValue()).size(), 36));
    wu = std::max(wu, s.unit().size());
  }
  auto row = [&](const std::string& n, const std::string& t, const std::string& d, const std::string& u,
                 const std::string& m) {
    out << std::left << std::setw(static_cast<int>(wn)) << n << "  " << std::setw(static_cast<int>(wt)) << t << "  "
        << std::setw(static_cast<int>(wd)) << d << "  " << std::setw(static_cast<int>(wu)) << u << "  " << m << '\n';
  };
  row("parameter", "type", "default", "unit", "meaning");
  for (const auto& s : specs_) {
    std::string m = s.meaning();
    const std::string c = s.constraints();
    if (!c.empty()) m += " [" + c + "]";
    const std::string now = formatValue(s.value()), def = formatValue(s.defaultValue());
    if (now != def) m += " (now " + now + ", from " + s.origin() + ")";
    row(s.name(), toString(s.type()), def, s.unit().empty() ? "-" : s.unit(), m);
  }
}

}  // namespace rover::study
