#include "rover/studies/Chapter4Table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "rover/core/Error.hpp"

namespace rover::study {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string significant(double x) { return std::isfinite(x) ? fourDigits(x) : "n/a"; }

std::string yesNo(double x) {
  if (!std::isfinite(x)) return "n/a";
  return x == 1.0 ? "yes" : x == 0.0 ? "no" : significant(x);
}

}  // namespace

std::vector<StudyComparison> readChapter4Results(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string() + ": not a directory (expected results/<study>/...)");
  std::vector<StudyComparison> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const fs::path f = e.path() / "thesis_comparison.csv";
    if (e.is_directory() && fs::is_regular_file(f)) out.push_back({e.path().filename().string(), readThesisComparison(f)});
  }
  if (out.empty()) throw InputError(dir.string() + ": no <study>/thesis_comparison.csv in it");
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.study < b.study; });
  return out;
}

std::string chapter4Table(const std::vector<StudyComparison>& studies) {
  std::ostringstream s;
  s << "| study | item | thesis | ours | unit | relative difference | note |\n";
  s << "|---|---|---|---|---|---|---|\n";
  for (const auto& st : studies)
    for (const auto& r : st.rows) {
      const bool trend = isTrend(r);
      std::string rel;
      const double d = relativeDifference(r.thesis_value, r.our_value);
      if (!trend && std::isfinite(d)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * d);
        rel = buf;
      }
      s << "| `" << escape(st.study) << "` | " << escape(r.item) << " | "
        << (trend ? yesNo(r.thesis_value) : significant(r.thesis_value)) << " | "
        << (trend ? yesNo(r.our_value) : significant(r.our_value)) << " | " << escape(r.unit) << " | " << rel << " | "
        << escape(r.note) << " |\n";
    }
  return s.str();
}

}  // namespace rover::study
