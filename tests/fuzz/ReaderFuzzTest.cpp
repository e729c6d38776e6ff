// Seeded mutation fuzzing of the five readers of user files (issue 18): soil
// TOML, rover description TOML, optimize_loads curves CSV, identify_soil
// experiment CSV and the sweep journal. The seeds are the shipped files (and,
// for the journal, one written here in the journal format); each is mutated
// by byte flips, deletions, insertions of hostile tokens, line duplications,
// deletions and swaps, and truncations, with a std::mt19937_64 of fixed seed,
// so that every run parses exactly the same inputs.
//
// The property: a reader either returns a value that satisfies the documented
// invariants of its format (checked here independently of the reader, from
// the header comments) or throws a rover::Error. Any other exception, or a
// crash (caught by the test dying; under the asan preset also any memory
// error), fails. On failure the test prints the case number and the mutated
// input, which reproduces it (the generator is deterministic).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "TestTempDir.hpp"
#include "rover/core/Error.hpp"
#include "rover/identify/Experiment.hpp"
#include "rover/optimize/loads/CurveFile.hpp"
#include "rover/optimize/sweep/Journal.hpp"
#include "rover/optimize/sweep/ResultFile.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/terramechanics/Soil.hpp"
#include "rover/terramechanics/SoilFile.hpp"

namespace fs = std::filesystem;
using namespace rover;

namespace {

/// Cases per reader: 5 readers x 2400 = 12000 mutated inputs (issue 18 asks for >= 1e4 in total).
constexpr int kCasesPerReader = 2400;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> shippedFiles(const std::string& folder, const std::string& ext) {
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(fs::path(ROVER_SOURCE_DIR) / "data" / folder))
    if (e.path().extension() == ext) paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());  // directory order is not deterministic
  std::vector<std::string> texts;
  for (const auto& p : paths) texts.push_back(slurp(p));
  return texts;
}

/// The mutation operators. Tokens are those that break number parsing, range
/// checks, TOML and CSV structure, and string handling.
class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::string mutate(std::string text) {
    const int rounds = 1 + static_cast<int>(below(4));
    for (int r = 0; r < rounds; ++r) text = once(std::move(text));
    return text;
  }

  std::size_t below(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }

 private:
  std::string token() {
    static const std::vector<std::string> tokens{
        "nan", "inf", "-inf", "+inf", "1e308", "-1e308", "1e309", "1e-300", "1e-320", "0", "-0", "-1", "-",
        "\"", "'", "[", "]", "[[", "]]", "{", "}", "=", ",", ",,", "\n", "\r\n", "#", ".", "e", "E+", "0x1p3",
        "18446744073709551617", "9223372036854775808", "-9223372036854775809", "1_000", "true", "\\", "\"\"\"",
        std::string(1, '\0'), std::string("\0\0", 2), "\xff\xfe", "\xc3\x28", "\t", " ", "name", "mass", "id",
        "slip", "wheel", "ok", "failed"};
    const std::size_t k = below(tokens.size() + 2);
    if (k == tokens.size()) return std::string(1000 + below(70000), static_cast<char>('0' + below(10)));  // long line
    if (k == tokens.size() + 1) return std::string(1 + below(64), static_cast<char>(below(256)));
    return tokens[k];
  }

  std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < text.size()) {
      const std::size_t end = text.find('\n', start);
      if (end == std::string::npos) {
        out.push_back(text.substr(start));
        break;
      }
      out.push_back(text.substr(start, end - start + 1));
      start = end + 1;
    }
    return out;
  }
  static std::string join(const std::vector<std::string>& ls) {
    std::string s;
    for (const auto& l : ls) s += l;
    return s;
  }

  std::string once(std::string text) {
    switch (below(9)) {
      case 0:  // flip one bit
        if (!text.empty()) text[below(text.size())] ^= static_cast<char>(1u << below(8));
        return text;
      case 1: {  // delete a short range
        if (text.empty()) return text;
        const std::size_t at = below(text.size());
        return text.erase(at, 1 + below(16));
      }
      case 2:  // insert a token
        return text.insert(below(text.size() + 1), token());
      case 3: {  // replace a number by a token: the values the range checks must catch
        std::vector<std::size_t> starts;
        for (std::size_t i = 0; i < text.size(); ++i)
          if (std::isdigit(static_cast<unsigned char>(text[i])) &&
              (i == 0 || !std::isalnum(static_cast<unsigned char>(text[i - 1]))))
            starts.push_back(i);
        if (starts.empty()) return text;
        const std::size_t at = starts[below(starts.size())];
        std::size_t end = at;
        while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '.' ||
                                     text[end] == '-' || text[end] == '+'))
          ++end;
        return text.replace(at, end - at, token());
      }
      case 4: {  // duplicate a line
        auto ls = lines(text);
        if (ls.empty()) return text;
        const std::size_t k = below(ls.size());
        ls.insert(ls.begin() + static_cast<std::ptrdiff_t>(below(ls.size() + 1)), ls[k]);
        return join(ls);
      }
      case 5: {  // delete a line
        auto ls = lines(text);
        if (ls.empty()) return text;
        ls.erase(ls.begin() + static_cast<std::ptrdiff_t>(below(ls.size())));
        return join(ls);
      }
      case 6: {  // swap two lines
        auto ls = lines(text);
        if (ls.size() < 2) return text;
        std::swap(ls[below(ls.size())], ls[below(ls.size())]);
        return join(ls);
      }
      case 7:  // truncate
        return text.substr(0, below(text.size() + 1));
      default: {  // overwrite a byte with a random one
        if (!text.empty()) text[below(text.size())] = static_cast<char>(below(256));
        return text;
      }
    }
  }

  std::mt19937_64 rng_;
};

/// The whole failing input, kept for reproduction (the message shows only its start).
std::string keep(const std::string& reader, int k, const std::string& input) {
  const fs::path p = fs::temp_directory_path() / ("rover_fuzz_" + reader + "_" + std::to_string(k) + ".txt");
  std::ofstream(p, std::ios::binary) << input;
  return "\n(whole input in " + p.string() + ")";
}

std::string printable(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 4000)) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n' || (u >= 0x20 && u < 0x7f)) {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    }
  }
  if (s.size() > 4000) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

struct Tally {
  int parsed = 0, rejected = 0;
};

/// Runs `cases` mutated inputs through `parse_and_check`, which returns a
/// violated invariant ("" when the value is admissible) or throws.
/// `generate` makes the k-th input (default: one seed, mutated).
Tally fuzz(const std::string& reader, const std::vector<std::string>& seeds, std::uint64_t seed,
           const std::function<std::string(const std::string&, std::size_t)>& parse_and_check,
           const std::function<std::string(Mutator&)>& generate = {}) {
  Tally t;
  Mutator m(seed);
  for (int k = 0; k < kCasesPerReader; ++k) {
    const std::string input = generate ? generate(m) : m.mutate(seeds[m.below(seeds.size())]);
    try {
      const std::string violated = parse_and_check(input, static_cast<std::size_t>(k));
      if (!violated.empty()) {
        ADD_FAILURE() << reader << " case " << k << ": accepted an input whose value violates: " << violated
                      << "\n--- input ---\n"
                      << printable(input) << keep(reader, k, input);
        return t;
      }
      ++t.parsed;
    } catch (const Error& e) {
      // The one-line message convention: a tool prints what() as its single stderr line.
      if (std::string(e.what()).find('\n') != std::string::npos || std::string(e.what()).empty()) {
        ADD_FAILURE() << reader << " case " << k << ": error message is not one non-empty line: " << e.what()
                      << "\n--- input ---\n"
                      << printable(input) << keep(reader, k, input);
        return t;
      }
      ++t.rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << reader << " case " << k << ": threw a non-rover exception: " << e.what()
                    << "\n--- input ---\n"
                    << printable(input) << keep(reader, k, input);
      return t;
    } catch (...) {
      ADD_FAILURE() << reader << " case " << k << ": threw a non-exception\n--- input ---\n" << printable(input) << keep(reader, k, input);
      return t;
    }
  }
  // Both outcomes must occur, else the mutations are too weak (all accepted)
  // or the seeds are broken (all rejected).
  EXPECT_GT(t.parsed, 0) << reader;
  EXPECT_GT(t.rejected, kCasesPerReader / 10) << reader;
  std::cout << reader << ": " << t.parsed << " parsed, " << t.rejected << " rejected\n";
  return t;
}

bool isFinite(double x) { return std::isfinite(x); }

}  // namespace

TEST(ReaderFuzz, SoilToml) {
  const auto seeds = shippedFiles("soils", ".toml");
  ASSERT_GE(seeds.size(), 10u);
  for (const auto& s : seeds) ASSERT_NO_THROW(terra::parseSoil(s, "seed.toml"));
  fuzz("soil", seeds, 0x50115eedULL, [](const std::string& text, std::size_t k) -> std::string {
    // Every other case with a wheel width, which enables the k_c/b + k_phi > 0 check.
    const std::vector<double> widths{0.15};
    const bool with_width = k % 2 == 1;
    const terra::Soil soil = with_width ? terra::parseSoil(text, "fuzz.toml", widths) : terra::parseSoil(text, "fuzz.toml");
    try {
      terra::validateSoil(soil);
      if (with_width) terra::validateSoilForWidth(soil, 0.15);
    } catch (const Error& e) {
      return std::string("validateSoil: ") + e.what();
    }
    // Round trip: what formatSoil writes must read back to the same soil.
    const terra::Soil again = terra::parseSoil(terra::formatSoil(soil), "roundtrip.toml");
    if (again.n != soil.n || again.c != soil.c || again.k_c != soil.k_c || again.k_phi != soil.k_phi ||
        again.K != soil.K)
      return "formatSoil/parseSoil round trip changed the soil";
    return "";
  });
}

TEST(ReaderFuzz, RoverDescriptionToml) {
  const fs::path base = fs::path(ROVER_SOURCE_DIR) / "data" / "rovers";  // soil paths are relative to it
  // data/rovers also holds the planar-rover files of Chapter 3 (another
  // format): the seeds are the description files among them.
  std::vector<std::string> seeds;
  for (const auto& s : shippedFiles("rovers", ".toml")) try {
      description::parseRoverDescription(s, "seed.toml", base);
      seeds.push_back(s);
    } catch (const Error&) {
    }
  ASSERT_GE(seeds.size(), 3u);
  fuzz("rover", seeds, 0x20fe5eedULL, [&](const std::string& text, std::size_t) -> std::string {
    const auto d = description::parseRoverDescription(text, "fuzz.toml", base);
    if (d.bodies.empty()) return "no body";
    for (const auto& b : d.bodies) {
      if (!(b.mass > 0) || !isFinite(b.mass)) return "body '" + b.name + "' mass not positive and finite";
      if (!b.com_W.allFinite() || !b.inertia_W.allFinite()) return "body '" + b.name + "' non-finite CoM or inertia";
      if ((b.inertia_W - b.inertia_W.transpose()).norm() > 1e-9 * (1 + b.inertia_W.norm()))
        return "body '" + b.name + "' inertia not symmetric";
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(b.inertia_W);
      if (!(eig.eigenvalues().minCoeff() > 0)) return "body '" + b.name + "' inertia not positive definite";
    }
    for (const auto& w : d.wheels)
      if (!(w.radius > 0 && w.width > 0 && isFinite(w.radius) && isFinite(w.width))) return "wheel radius/width";
    for (const auto& p : d.parameters)
      if (!(p.min <= p.default_value && p.default_value <= p.max) || !isFinite(p.min) || !isFinite(p.max))
        return "design parameter '" + p.name + "' default outside [min, max]";
    if (!(d.totalMass() > 0) || !isFinite(d.totalMass())) return "total mass";
    return "";
  });
}

TEST(ReaderFuzz, CurvesCsv) {
  const auto seeds = shippedFiles("curves", ".csv");
  ASSERT_GE(seeds.size(), 2u);
  for (const auto& s : seeds) ASSERT_NO_THROW(opt::parseCurveFile(s, "seed.csv"));
  fuzz("curves", seeds, 0xc0e5eedULL, [](const std::string& text, std::size_t) -> std::string {
    const auto groups = opt::parseCurveFile(text, "fuzz.csv");
    if (groups.empty()) return "no wheel group";
    std::set<std::string> names;
    for (const auto& g : groups) {
      if (g.name.empty() || !names.insert(g.name).second) return "empty or repeated wheel name";
      if (!g.curve) return "no curve";
      if (g.multiplicity < 1) return "multiplicity < 1";
      if (!(g.min_load >= 0) || !(g.min_load <= g.max_load) || std::isnan(g.max_load)) return "bad load bounds";
      // Coefficients must be finite numbers: F_D(0) = c0.
      if (!isFinite(g.curve->evaluate(0.0).drawbar_pull)) return "curve '" + g.name + "' has a non-finite c0";
    }
    return "";
  });
}

TEST(ReaderFuzz, ExperimentCsv) {
  // data/experiments also holds the thesis's Table 4.6 (drawbar pull vs
  // NFD, another format): the seeds are the files identify_soil reads,
  // and one without the geometry columns.
  std::vector<std::string> seeds;
  for (const auto& s : shippedFiles("experiments", ".csv")) try {
      ident::parseExperiments(s, "seed.csv", {0.175, 0.15});
      seeds.push_back(s);
    } catch (const Error&) {
    }
  ASSERT_GE(seeds.size(), 1u);
  seeds.push_back(
      "# minimal, geometry from the caller\nslip,drawbar_pull_N,normal_load_N,sinkage_m\n0.05,-8.9,150,0.0147\n"
      "0.3,20.5,225,\n0.6,41,300,0.03\n");
  fuzz("experiments", seeds, 0xe4e5eedULL, [](const std::string& text, std::size_t k) -> std::string {
    // Half the cases without geometry defaults: the columns are then required.
    const ident::GeometryDefaults defaults =
        k % 2 == 0 ? ident::GeometryDefaults{0.175, 0.15} : ident::GeometryDefaults{};
    const auto set = ident::parseExperiments(text, "fuzz.csv", defaults);
    if (set.rows.empty()) return "no data row";
    for (const auto& r : set.rows) {
      const std::string at = " (line " + std::to_string(r.line) + ")";
      if (!isFinite(r.slip) || r.slip < -1 || r.slip > 1) return "slip outside [-1, 1]" + at;
      if (!isFinite(r.drawbar_pull)) return "drawbar pull not finite" + at;
      if (!isFinite(r.normal_load) || !(r.normal_load > 0)) return "load not positive" + at;
      if (!isFinite(r.radius) || !(r.radius > 0) || !isFinite(r.width) || !(r.width > 0)) return "geometry" + at;
      if (!isFinite(r.weight) || !(r.weight > 0)) return "weight" + at;
      if (r.pass < 1) return "pass < 1" + at;
      if (r.sinkage && (!(*r.sinkage >= 0) || !(*r.sinkage < r.radius))) return "sinkage outside [0, r)" + at;
    }
    return "";
  });
}

TEST(ReaderFuzz, SweepJournal) {
  // A journal as a sweep over (load_N, soil) with one output writes it: the
  // preamble, the header, then rows in completion order (one failed).
  const opt::ResultLayout layout({"load_N", "soil"}, {"sinkage_m"});
  constexpr std::size_t total = 6;
  const std::string preamble = opt::journalPreamble("00000000deadbeef", total, opt::Shard{}, layout);
  std::string journal = preamble;
  journal += "3,77,400,B,ok,0.031,,0.01\n";
  journal += "0,11,50,A,ok,0.004,,0.02\n";
  journal += "5,99,400,A,failed,,\"no convergence, residual 1 N\",0.5\n";
  journal += "1,22,100,A,ok,0.0071,,0.01\n";
  {
    // The seed itself must recover its four rows, else the fuzz tests nothing.
    rover::test::TestTempDir dir("fuzz_journal_seed");
    const fs::path base = dir / "results.journal.csv";
    std::ofstream(base, std::ios::binary) << journal;
    ASSERT_EQ(opt::recoverJournals(base, preamble, layout, opt::Shard{}, total).rows.size(), 4u);
  }
  rover::test::TestTempDir dir("fuzz_journal");
  const fs::path base = dir / "results.journal.csv";
  const std::string body = journal.substr(preamble.size());
  // Most cases keep the preamble intact so that the rows get parsed; the
  // rest exercise the "written by a different sweep" check.
  const auto generate = [&](Mutator& m) { return m.below(5) != 0 ? preamble + m.mutate(body) : m.mutate(journal); };
  fuzz("journal", {journal}, 0x10a5eedULL, [&](const std::string& input, std::size_t) -> std::string {
    {
      std::ofstream out(base, std::ios::binary | std::ios::trunc);
      out << input;
    }
    const auto rec = opt::recoverJournals(base, preamble, layout, opt::Shard{}, total);
    std::set<std::size_t> ids;
    for (const auto& r : rec.rows) {
      if (r.id >= total) return "row id " + std::to_string(r.id) + " >= total";
      if (!ids.insert(r.id).second) return "row id repeated";
      if (r.row.empty() || r.row.back() != '\n') return "row without its newline";
    }
    // recoverJournals cuts a trailing partial line: what is left ends in '\n'.
    const std::string after = slurp(base);
    if (!after.empty() && after.back() != '\n' && after.size() >= preamble.size()) return "partial line left";
    return "";
  }, generate);
}
