#include "rover/core/TomlFields.hpp"

#include <cmath>

#include "rover/core/Error.hpp"

namespace rover {

toml::table parseTomlText(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source, static_cast<int>(e.source().begin.line), "",
                     "TOML syntax error: " + std::string(e.description()));
  }
}

int tomlLine(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

int tomlLineOfField(const toml::table& root, const std::string& field) {
  const auto dot = field.find('.');
  const toml::node* node = nullptr;
  if (dot == std::string::npos) {
    node = root.get(field);
  } else if (auto t = root.get(field.substr(0, dot)); t && t->is_table()) {
    node = t->as_table()->get(field.substr(dot + 1));
  }
  return node ? tomlLine(*node) : 1;
}

const toml::table* TomlFields::table(const toml::table& parent, const char* key, bool required) const {
  const toml::node* node = parent.get(key);
  if (!node) {
    if (required) throw InputError(source_, 1, key, "missing table [" + std::string(key) + "] (required)");
    return nullptr;
  }
  if (auto t = node->as_table()) return t;
  throw InputError(source_, tomlLine(*node), key, "expected a table [" + std::string(key) + "]");
}

const toml::table* TomlFields::section(const toml::table& parent, const char* key, bool required,
                                       const std::set<std::string>& known, int& line) const {
  const toml::table* t = table(parent, key, required);
  if (t) {
    line = tomlLine(*parent.get(key));
    rejectUnknown(*t, std::string(key) + ".", known);
  }
  return t;
}

double TomlFields::number(const toml::table& t, const std::string& prefix, const char* key, bool required,
                          double fallback, int table_line) const {
  const toml::node* node = t.get(key);
  if (!node) {
    if (required) throw InputError(source_, table_line, prefix + key, "missing (required)");
    return fallback;
  }
  if (auto v = node->as_floating_point()) return v->get();
  if (auto v = node->as_integer()) return static_cast<double>(v->get());
  throw InputError(source_, tomlLine(*node), prefix + key, "expected a number");
}

double TomlFields::finiteNumber(const toml::table& t, const std::string& prefix, const char* key, bool required,
                                double fallback, int table_line) const {
  const double x = number(t, prefix, key, required, fallback, table_line);
  if (!std::isfinite(x)) {
    const toml::node* node = t.get(key);
    throw InputError(source_, node ? tomlLine(*node) : table_line, prefix + key, "must be finite");
  }
  return x;
}

std::string TomlFields::text(const toml::table& t, const std::string& prefix, const char* key, bool required,
                             int table_line) const {
  const toml::node* node = t.get(key);
  if (!node) {
    if (required) throw InputError(source_, table_line, prefix + key, "missing (required)");
    return "";
  }
  if (auto v = node->as_string()) return v->get();
  throw InputError(source_, tomlLine(*node), prefix + key, "expected a string");
}

bool TomlFields::boolean(const toml::table& t, const std::string& prefix, const char* key, bool fallback) const {
  const toml::node* node = t.get(key);
  if (!node) return fallback;
  if (auto v = node->as_boolean()) return v->get();
  throw InputError(source_, tomlLine(*node), prefix + key, "expected true or false");
}

void TomlFields::require(bool ok, const toml::table& t, const std::string& prefix, const char* key,
                         const std::string& problem) const {
  if (ok) return;
  const toml::node* node = t.get(key);
  throw InputError(source_, node ? tomlLine(*node) : 1, prefix + key, problem);
}

void TomlFields::rejectUnknown(const toml::table& t, const std::string& prefix,
                               const std::set<std::string>& known) const {
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    if (!known.count(k)) throw InputError(source_, tomlLine(node), prefix + k, "unknown key");
  }
}

}  // namespace rover
