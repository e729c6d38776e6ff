// The HTML study report (`studies report`): the pages are well-formed, every
// link and image resolves inside the results folder, the comparison is
// coloured by the size of the difference, and a real headless browser
// (Debian chromium) renders them with the plots, tables and links present
// and no console message.
#include "rover/studies/StudyReport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "ChildProcess.hpp"
#include "rover/studies/ThesisComparison.hpp"

namespace rover::test {
namespace {

/// Independent well-formedness check of a page written as XML-compatible
/// HTML5: balanced elements, quoted attributes, valid entities, one root.
/// Returns an empty string when the page is well formed, else the first fault.
std::string wellFormednessFault(const std::string& s) {
  std::vector<std::string> open;
  int roots = 0;
  std::size_t i = 0;
  static const std::regex entity(R"(^&(?:[A-Za-z][A-Za-z0-9]*|#[0-9]+|#x[0-9A-Fa-f]+);)");
  auto at = [&](std::size_t pos) { return " at byte " + std::to_string(pos); };
  while (i < s.size()) {
    if (s[i] == '&') {
      std::smatch m;
      const std::string tail = s.substr(i, 16);
      if (!std::regex_search(tail, m, entity)) return "bad entity" + at(i) + ": " + tail;
      i += m.length(0);
      continue;
    }
    if (s[i] != '<') {
      ++i;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const auto e = s.find("-->", i);
      if (e == std::string::npos) return "unterminated comment" + at(i);
      i = e + 3;
      continue;
    }
    if (s.compare(i, 9, "<!DOCTYPE") == 0) {
      if (i != 0) return "DOCTYPE not first" + at(i);
      i = s.find('>', i) + 1;
      continue;
    }
    if (s.compare(i, 2, "</") == 0) {
      const auto e = s.find('>', i);
      if (e == std::string::npos) return "unterminated end tag" + at(i);
      const std::string name = s.substr(i + 2, e - i - 2);
      if (open.empty() || open.back() != name)
        return "end tag </" + name + "> does not close <" + (open.empty() ? std::string("nothing") : open.back()) + ">" +
               at(i);
      open.pop_back();
      i = e + 1;
      continue;
    }
    // Start tag: name, then name="value" or name='value' attributes.
    std::size_t j = i + 1;
    while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == ':' || s[j] == '-')) ++j;
    const std::string name = s.substr(i + 1, j - i - 1);
    if (name.empty()) return "stray '<'" + at(i);
    std::set<std::string> attrs;
    for (;;) {
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size()) return "unterminated start tag <" + name + ">" + at(i);
      if (s[j] == '>' || s.compare(j, 2, "/>") == 0) break;
      std::size_t k = j;
      while (k < s.size() && s[k] != '=' && !std::isspace(static_cast<unsigned char>(s[k])) && s[k] != '>') ++k;
      const std::string attr = s.substr(j, k - j);
      if (k >= s.size() || s[k] != '=') return "attribute '" + attr + "' without a value in <" + name + ">" + at(j);
      if (!attrs.insert(attr).second) return "duplicate attribute '" + attr + "' in <" + name + ">" + at(j);
      const char q = s[k + 1];
      if (q != '"' && q != '\'') return "unquoted attribute '" + attr + "' in <" + name + ">" + at(j);
      const auto e = s.find(q, k + 2);
      if (e == std::string::npos) return "unterminated attribute value" + at(k);
      if (s.substr(k + 2, e - k - 2).find('<') != std::string::npos) return "'<' in an attribute value" + at(k);
      j = e + 1;
    }
    if (open.empty()) ++roots;
    if (s.compare(j, 2, "/>") == 0) {
      i = j + 2;
    } else {
      open.push_back(name);
      i = j + 1;
    }
  }
  if (!open.empty()) return "unclosed <" + open.back() + ">";
  if (roots != 1) return std::to_string(roots) + " root elements";
  return "";
}

/// Every relative href and src of a page (fragments dropped, %XX decoded).
std::vector<std::string> relativeLinks(const std::string& page) {
  static const std::regex link(R"re((?:href|src)="([^"#:]+)(?:#[^"]*)?")re");
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), link); it != std::sregex_iterator(); ++it) {
    std::string raw = (*it)[1].str(), decoded;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '%' && i + 2 < raw.size()) {
        decoded += static_cast<char>(std::stoi(raw.substr(i + 1, 2), nullptr, 16));
        i += 2;
      } else {
        decoded += raw[i];
      }
    }
    out.push_back(decoded);
  }
  return out;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

/// A results folder as a run leaves it: a real study run (fd_vs_fn, small),
/// its thesis comparison, and a tool's folder without meta.json.
struct ReportFixture {
  fs::path dir;
  ReportFixture() : dir(scratch("report")) {
    Child run({bin("fd_vs_fn"), "--out", (dir / "fd_vs_fn").string(), "--quiet", "--set", "soils=A", "--set",
               "slips=0.3", "--set", "loads=50,100,150"},
              dir / "fd_vs_fn_run");
    EXPECT_EQ(run.wait(), 0) << run.err();
    // One row per kind of difference (2 %, 10 %, 40 %, a trend that holds
    // and one that does not), with the characters HTML must escape.
    study::writeThesisComparison(dir / "fd_vs_fn" / "thesis_comparison.csv",
                                 {{"F_D at 100 N <slip 30 %>", 50.0, 51.0, "N", "thesis L1 & L2"},
                                  {"F_D at 150 N", 50.0, 55.0, "N", "thesis L3"},
                                  {"F_D at 50 N", 50.0, 70.0, "N", "thesis L4 \"quoted\""},
                                  study::trendRow("F_D grows with F_n", true, "slope of F_D vs F_n > 0"),
                                  study::trendRow("F_D saturates", false, "second difference < 0")});
    fs::create_directories(dir / "single wheel");
    std::ofstream(dir / "single wheel" / "A.csv") << "slip,load_N,drawbar_pull_N\n0.3,100,42.5\n";
    Child rep({bin("studies"), "report", dir.string()}, dir / "report_run");
    status = rep.wait();
    out = rep.out();
    err = rep.err();
  }
  int status = -1;
  std::string out, err;
};

const ReportFixture& fixture() {
  static const ReportFixture f;
  return f;
}

TEST(StudyReport, InlinedSvgIdsArePrefixedWithTheirReferences) {
  const std::string svg =
      "<?xml version=\"1.0\" standalone=\"no\"?>\n<svg viewBox=\"0 0 10 10\">\n<defs><path id='gpPt0' d='M0,0'/>"
      "<linearGradient id=\"g\"/></defs><use xlink:href='#gpPt0'/><rect fill=\"url(#g)\" href=\"#g\"/></svg>";
  const std::string s = study::inlineSvg(svg, "p3-");
  EXPECT_EQ(s.rfind("<svg", 0), 0u) << s;  // prolog gone
  EXPECT_NE(s.find("id='p3-gpPt0'"), std::string::npos);
  EXPECT_NE(s.find("id=\"p3-g\""), std::string::npos);
  EXPECT_NE(s.find("xlink:href='#p3-gpPt0'"), std::string::npos);
  EXPECT_NE(s.find("url(#p3-g)"), std::string::npos);
  EXPECT_NE(s.find("href=\"#p3-g\""), std::string::npos);
  EXPECT_EQ(s.find("id='gpPt0'"), std::string::npos);  // no unprefixed id or reference left
  EXPECT_EQ(s.find("'#gpPt0'"), std::string::npos);
  EXPECT_EQ(s.find("url(#g)"), std::string::npos);
}

TEST(StudyReport, DifferencesAreClassedBySize) {
  EXPECT_EQ(study::differenceClass(0.0), "close");
  EXPECT_EQ(study::differenceClass(-0.049), "close");
  EXPECT_EQ(study::differenceClass(0.05), "fair");
  EXPECT_EQ(study::differenceClass(-0.19), "fair");
  EXPECT_EQ(study::differenceClass(0.2), "far");
  EXPECT_EQ(study::differenceClass(std::nan("")), "na");
}

TEST(StudyReport, EveryPageIsWellFormedAndEveryLinkResolves) {
  const auto& f = fixture();
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_TRUE(f.err.empty()) << f.err;
  for (const fs::path& page : {f.dir / "index.html", f.dir / "fd_vs_fn" / "report.html",
                              f.dir / "single wheel" / "report.html"}) {
    ASSERT_TRUE(fs::exists(page)) << page;
    const std::string html = readFile(page);
    EXPECT_EQ(wellFormednessFault(html), "") << page;
    EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org"))  // only SVG namespaces, no network
        << page;
    EXPECT_EQ(html.find("<script"), std::string::npos) << page;
    for (const auto& link : relativeLinks(html)) EXPECT_TRUE(fs::exists(page.parent_path() / link)) << page << ": " << link;
  }
}

TEST(StudyReport, StudyPageShowsTheComparisonPlotsParametersAndProvenance) {
  const auto& f = fixture();
  ASSERT_EQ(f.status, 0) << f.err;
  const std::string html = readFile(f.dir / "fd_vs_fn" / "report.html");
  // Coloured by size: 2 % close, 10 % fair, 40 % far; trends by whether they hold.
  EXPECT_NE(html.find("<tr class=\"close\"><td>F_D at 100 N &lt;slip 30 %&gt;</td>"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"fair\"><td>F_D at 150 N</td>"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"far\"><td>F_D at 50 N</td>"), std::string::npos);
  EXPECT_NE(html.find("+40.0 %"), std::string::npos);
  EXPECT_NE(html.find("thesis L4 &quot;quoted&quot;"), std::string::npos);
  EXPECT_NE(html.find(">holds<"), std::string::npos);
  EXPECT_NE(html.find(">does not hold<"), std::string::npos);
  EXPECT_NE(html.find("3 numbers: 1 close, 1 fair, 1 far; 1 of 2 trends hold"), std::string::npos);
  // One inline SVG per plot in meta.json, with ids made unique.
  const std::string meta = readFile(f.dir / "fd_vs_fn" / "meta.json");
  const std::size_t plots = count(meta.substr(meta.find("\"plots\"")), "fd_vs_fn_");
  EXPECT_GE(plots, 1u);
  if (fs::exists(f.dir / "fd_vs_fn" / "fd_vs_fn_A.svg")) {
    EXPECT_EQ(count(html, "<svg"), plots);
    EXPECT_EQ(count(html, "id=\"p0-gnuplot_canvas\""), 1u);
  }
  // Parameters with the units the runner recorded; provenance.
  EXPECT_NE(html.find("<td><code>loads</code></td><td>50, 100, 150</td><td>N</td>"), std::string::npos);
  EXPECT_NE(html.find("<dt>Version</dt>"), std::string::npos);
  EXPECT_NE(html.find("<dt>Wall time</dt>"), std::string::npos);
  EXPECT_NE(html.find("Input files"), std::string::npos);
}

TEST(StudyReport, IndexListsEveryFolderWithItsHeadline) {
  const auto& f = fixture();
  ASSERT_EQ(f.status, 0) << f.err;
  const std::string html = readFile(f.dir / "index.html");
  EXPECT_EQ(count(html, "<article class=\"card\""), 2u);
  EXPECT_NE(html.find("href=\"single%20wheel/report.html\""), std::string::npos);
  EXPECT_NE(html.find("<span class=\"far\">3 numbers: 1 close, 1 fair, 1 far; 1 of 2 trends hold</span>"),
            std::string::npos);
  EXPECT_NE(html.find("Figs. 4.3 and 4.4"), std::string::npos);
}

TEST(StudyReport, NotADirectoryExitsTwoWithOneLine) {
  const fs::path dir = scratch("report_bad");
  Child rep({bin("studies"), "report", (dir / "missing").string()}, dir / "run");
  EXPECT_EQ(rep.wait(), 2);
  EXPECT_EQ(count(rep.err(), "\n"), 1u) << rep.err();
  EXPECT_NE(rep.err().find("is not a directory"), std::string::npos) << rep.err();
  EXPECT_TRUE(rep.out().empty());
  EXPECT_FALSE(fs::exists(dir / "missing"));
}

/// The browser, or empty when it is not installed.
std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (fs::exists(p)) return p;
  return "";
}

TEST(StudyReport, HeadlessChromiumRendersThePagesWithoutConsoleMessages) {
  const std::string browser = chromium();
  if (browser.empty())
    GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it: apt-get install chromium); "
                    "the headless-browser check of the report is skipped";
  const auto& f = fixture();
  ASSERT_EQ(f.status, 0) << f.err;
  struct Expect {
    fs::path page;
    std::size_t min_svg, min_tables, min_links, min_images;
  };
  const std::vector<Expect> pages{{f.dir / "index.html", 0, 0, 3, 1},
                                  {f.dir / "fd_vs_fn" / "report.html", 1, 3, 5, 0},
                                  {f.dir / "single wheel" / "report.html", 0, 1, 2, 0}};
  for (const auto& e : pages) {
    const fs::path profile = scratch("chromium_profile");
    Child c({browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
             "--disable-extensions",
             "--user-data-dir=" + profile.string(), "--enable-logging=stderr", "--v=0", "--virtual-time-budget=5000",
             "--dump-dom", "file://" + e.page.string()},
            profile / "run", {"HOME=" + profile.string()});
    ASSERT_EQ(c.wait(), 0) << c.err();
    const std::string dom = c.out(), log = c.err();
    EXPECT_NE(dom.find("</html>"), std::string::npos) << e.page;
    EXPECT_GE(count(dom, "<svg"), e.min_svg) << e.page;
    EXPECT_GE(count(dom, "<table"), e.min_tables) << e.page;
    EXPECT_GE(count(dom, "<a href="), e.min_links) << e.page;
    EXPECT_GE(count(dom, "<img "), e.min_images) << e.page;
    // Console messages are logged as "[pid:tid:date:LEVEL:CONSOLE:line] ..."
    // (checked by hand with a page calling console.error: Chromium 156 on
    // Debian 12). A missing image is not logged: the link check above covers it.
    EXPECT_EQ(log.find(":CONSOLE"), std::string::npos) << e.page << "\n" << log;
    EXPECT_EQ(log.find("ERR_FILE_NOT_FOUND"), std::string::npos) << e.page << "\n" << log;
  }
}

}  // namespace
}  // namespace rover::test
