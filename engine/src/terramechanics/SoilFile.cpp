#include "rover/terramechanics/SoilFile.hpp"

#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::terra {
namespace {

int lineOf(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  double number(const toml::table& tbl, const std::string& prefix, const char* key, bool required,
                double fallback, int table_line) const {
    const toml::node* node = tbl.get(key);
    std::string field = prefix + key;
    if (!node) {
      if (required) throw InputError(source_, table_line, field, "missing (required)");
      return fallback;
    }
    if (auto v = node->as_floating_point()) return v->get();
    if (auto v = node->as_integer()) return static_cast<double>(v->get());
    throw InputError(source_, lineOf(*node), field, "expected a number");
  }

  std::string text(const toml::table& tbl, const char* key, bool required, int table_line) const {
    const toml::node* node = tbl.get(key);
    if (!node) {
      if (required) throw InputError(source_, table_line, key, "missing (required)");
      return "";
    }
    if (auto v = node->as_string()) return v->get();
    throw InputError(source_, lineOf(*node), key, "expected a string");
  }

  bool boolean(const toml::table& tbl, const std::string& prefix, const char* key, bool fallback) const {
    const toml::node* node = tbl.get(key);
    if (!node) return fallback;
    if (auto v = node->as_boolean()) return v->get();
    throw InputError(source_, lineOf(*node), prefix + key, "expected true or false");
  }

  void rejectUnknown(const toml::table& tbl, const std::string& prefix, const std::set<std::string>& known) const {
    for (auto&& [key, node] : tbl) {
      std::string k(key.str());
      if (!known.count(k)) throw InputError(source_, lineOf(node), prefix + k, "unknown key");
    }
  }

  const toml::table* subTable(const toml::table& root, const char* key) const {
    const toml::node* node = root.get(key);
    if (!node) return nullptr;
    if (auto t = node->as_table()) return t;
    throw InputError(source_, lineOf(*node), key, "expected a table [" + std::string(key) + "]");
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

// Line of the value that holds `field`, for validation errors reported after parsing.
int lineOfField(const toml::table& root, const std::string& field) {
  auto dot = field.find('.');
  const toml::node* node = nullptr;
  if (dot == std::string::npos) {
    node = root.get(field);
  } else if (auto t = root.get(field.substr(0, dot)); t && t->is_table()) {
    node = t->as_table()->get(field.substr(dot + 1));
  }
  return node ? lineOf(*node) : 1;
}

}  // namespace

Soil parseSoil(std::string_view text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source, static_cast<int>(e.source().begin.line), "",
                     "TOML syntax error: " + std::string(e.description()));
  }
  Reader r(source);
  r.rejectUnknown(root, "", {"name", "source", "n", "c", "phi_deg", "k_c", "k_phi", "K", "c_z", "stress_peak",
                             "multipass"});
  Soil s;
  s.name = r.text(root, "name", true, 1);
  s.source = r.text(root, "source", false, 1);
  s.n = r.number(root, "", "n", true, 0, 1);
  s.c = r.number(root, "", "c", true, 0, 1);
  s.phi = degToRad(r.number(root, "", "phi_deg", true, 0, 1));
  s.k_c = r.number(root, "", "k_c", true, 0, 1);
  s.k_phi = r.number(root, "", "k_phi", true, 0, 1);
  s.K = r.number(root, "", "K", true, 0, 1);
  s.c_z = r.number(root, "", "c_z", false, 0.0, 1);
  if (const toml::table* t = r.subTable(root, "stress_peak")) {
    int line = lineOf(*root.get("stress_peak"));
    r.rejectUnknown(*t, "stress_peak.", {"a0", "a1"});
    s.stress_peak.a0 = r.number(*t, "stress_peak.", "a0", false, s.stress_peak.a0, line);
    s.stress_peak.a1 = r.number(*t, "stress_peak.", "a1", false, s.stress_peak.a1, line);
  }
  if (const toml::table* t = r.subTable(root, "multipass")) {
    int line = lineOf(*root.get("multipass"));
    r.rejectUnknown(*t, "multipass.", {"k1", "k2", "k3", "moduli_follow_density"});
    auto& m = s.multipass;
    m.k1 = r.number(*t, "multipass.", "k1", false, m.k1, line);
    m.k2 = r.number(*t, "multipass.", "k2", false, m.k2, line);
    m.k3 = r.number(*t, "multipass.", "k3", false, m.k3, line);
    m.moduli_follow_density = r.boolean(*t, "multipass.", "moduli_follow_density", m.moduli_follow_density);
  }
  try {
    validateSoil(s, source);
  } catch (const InputError& e) {
    throw InputError(source, lineOfField(root, e.field()), e.field(), e.problem());
  }
  return s;
}

Soil loadSoil(const std::filesystem::path& path) { return parseSoil(readTextFile(path), path.string()); }

std::string formatSoil(const Soil& s, std::string_view comment) {
  std::ostringstream o;
  std::istringstream lines{std::string(comment)};
  for (std::string l; std::getline(lines, l);) o << "# " << l << '\n';
  auto quoted = [](const std::string& t) {
    std::string q = "\"";
    for (char ch : t) {
      if (ch == '"' || ch == '\\') q += '\\';
      q += ch;
    }
    return q + "\"";
  };
  auto num = [](double x) {
    std::string t = formatNumber(x);
    // TOML needs a decimal point or exponent to read the value as a float.
    if (t.find_first_of(".eE") == std::string::npos && t.find_first_of("ni") == std::string::npos) t += ".0";
    return t;
  };
  o << "name = " << quoted(s.name) << '\n';
  o << "source = " << quoted(s.source) << '\n';
  o << "n = " << num(s.n) << "           # sinkage exponent [-]\n";
  o << "c = " << num(s.c) << "           # cohesion [Pa]\n";
  o << "phi_deg = " << num(radToDeg(s.phi)) << "     # internal friction angle [deg]\n";
  o << "k_c = " << num(s.k_c) << "       # cohesive modulus [N/m^(n+1)]\n";
  o << "k_phi = " << num(s.k_phi) << "     # frictional modulus [N/m^(n+2)] (= " << formatNumber(kPhiToThesisUnits(s.k_phi))
    << " kN/m^(n+2))\n";
  o << "K = " << num(s.K) << "           # shear deformation modulus [m]\n";
  o << "c_z = " << num(s.c_z) << "         # Azimi normal damping [N s/m]\n";
  o << "\n[stress_peak]     # theta_m = (a0 + a1 i) theta_1\n";
  o << "a0 = " << num(s.stress_peak.a0) << '\n';
  o << "a1 = " << num(s.stress_peak.a1) << '\n';
  o << "\n[multipass]       # Senatore-Sandu constants, Eqs. 4.8-4.10\n";
  o << "k1 = " << num(s.multipass.k1) << '\n';
  o << "k2 = " << num(s.multipass.k2) << '\n';
  o << "k3 = " << num(s.multipass.k3) << '\n';
  o << "moduli_follow_density = " << (s.multipass.moduli_follow_density ? "true" : "false") << '\n';
  return o.str();
}

void saveSoil(const std::filesystem::path& path, const Soil& soil, std::string_view comment) {
  writeFileAtomic(path, formatSoil(soil, comment));
}

}  // namespace rover::terra
