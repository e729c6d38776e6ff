#include "rover/studies/StudyReport.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include <kainjow/mustache.hpp>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/core/JsonFile.hpp"
#include "rover/studies/ThesisComparison.hpp"

namespace rover::study {

namespace fs = std::filesystem;
namespace mu = kainjow::mustache;

namespace {

// ---------------------------------------------------------------------------
// Templates. One per page kind; the CSS is shared. Mustache escapes {{x}}
// for HTML; {{{x}}} is raw and used only for the CSS and the inlined SVGs.
// Every element is closed so that a page is well-formed XML as well as HTML5
// (tests/studies/StudyReportTest.cpp parses it so).

constexpr const char* kStyle = R"css(
:root { --fg: #1d1d1f; --muted: #5f6368; --line: #d7dbe0; --close: #e3f4e8; --fair: #fff3d1; --far: #fde1df; }
* { box-sizing: border-box; }
body { margin: 0 auto; max-width: 1180px; padding: 1rem; color: var(--fg);
       font: 16px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif; }
h1 { font-size: 1.6rem; margin: .4rem 0; } h2 { font-size: 1.25rem; margin-top: 2rem; border-bottom: 1px solid var(--line); }
a { color: #0b57d0; } code { font-size: .9em; }
.purpose { font-size: 1.05rem; } .muted, .size, .legend { color: var(--muted); font-size: .9rem; }
.table-wrap { overflow-x: auto; margin: .6rem 0 1.2rem; }
table { border-collapse: collapse; font-size: .9rem; min-width: 40%; }
caption { text-align: left; font-weight: 600; padding: .3rem 0; }
th, td { border: 1px solid var(--line); padding: .25rem .5rem; vertical-align: top; text-align: left; }
th { background: #f3f5f7; } td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.close td.diff, span.close { background: var(--close); } tr.fair td.diff, span.fair { background: var(--fair); }
tr.far td.diff, span.far { background: var(--far); }
span.close, span.fair, span.far { padding: 0 .3rem; border-radius: .2rem; }
figure { margin: 1rem 0; break-inside: avoid; } figure svg, figure img { width: 100%; max-width: 900px; height: auto; display: block; }
figcaption { font-size: .9rem; color: var(--muted); } figcaption a { margin-left: .4rem; }
dl.provenance { display: grid; grid-template-columns: max-content 1fr; gap: .2rem 1rem; font-size: .9rem; }
dl.provenance dt { font-weight: 600; } dl.provenance dd { margin: 0; overflow-wrap: anywhere; }
ul.files { columns: 2 18rem; font-size: .9rem; padding-left: 1.2rem; }
.cards { display: grid; grid-template-columns: repeat(auto-fill, minmax(17rem, 1fr)); gap: 1rem; }
.card { border: 1px solid var(--line); border-radius: .5rem; padding: .8rem; }
.card h2 { margin: 0 0 .4rem; font-size: 1.1rem; border: 0; } .card p { margin: .3rem 0; font-size: .92rem; }
.thumb { width: 100%; height: auto; border: 1px solid var(--line); background: #fff; }
@media print { nav, .noprint { display: none; } a { color: inherit; text-decoration: none; }
  body { max-width: none; font-size: 11pt; } .table-wrap { overflow: visible; } }
)css";

constexpr const char* kStudyPage = R"html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8"/>
<meta name="viewport" content="width=device-width, initial-scale=1"/>
<title>{{name}}: study report</title>
<style>{{{style}}}</style>
</head>
<body>
<nav><a href="../index.html">All studies</a></nav>
<header>
<h1>{{name}}</h1>
{{#has_purpose}}<p class="purpose">{{purpose}}</p>{{/has_purpose}}
{{#has_reproduces}}<p>Reproduces: <strong>{{reproduces}}</strong></p>{{/has_reproduces}}
{{#has_headline}}<p>Thesis comparison: <span class="{{headline_class}}">{{headline}}</span></p>{{/has_headline}}
</header>
{{#has_comparison}}
<section id="comparison">
<h2>Thesis beside ours</h2>
<p class="legend">From <a href="thesis_comparison.csv">thesis_comparison.csv</a>. Difference = (ours &#8722; thesis) / |thesis|, coloured: under {{close_pct}} %, under {{far_pct}} %, beyond. Trends: 1 = holds.</p>
<div class="table-wrap"><table class="comparison">
<thead><tr><th>Item</th><th>Thesis</th><th>Ours</th><th>Unit</th><th>Difference</th><th>Note</th></tr></thead>
<tbody>
{{#comparison}}<tr class="{{class}}"><td>{{item}}</td><td class="num">{{thesis}}</td><td class="num">{{ours}}</td><td>{{unit}}</td><td class="num diff">{{difference}}</td><td>{{note}}</td></tr>
{{/comparison}}</tbody>
</table></div>
</section>
{{/has_comparison}}
{{#has_plots}}
<section id="plots">
<h2>Plots</h2>
{{#plots}}<figure id="plot-{{anchor}}">
{{{svg}}}{{#png_only}}<img src="{{png}}" alt="{{name}}"/>{{/png_only}}
<figcaption>{{name}}{{#links}} <a href="{{href}}">{{label}}</a>{{/links}}</figcaption>
</figure>
{{/plots}}
</section>
{{/has_plots}}
{{#has_tables}}
<section id="tables">
<h2>Key numbers</h2>
{{#tables}}<div class="table-wrap"><table>
<caption><a href="{{href}}">{{file}}</a>{{#truncated}} <span class="muted">(first {{shown}} of {{total}} rows)</span>{{/truncated}}</caption>
<thead><tr>{{#header}}<th>{{.}}</th>{{/header}}</tr></thead>
<tbody>
{{#rows}}<tr>{{#cells}}<td>{{.}}</td>{{/cells}}</tr>
{{/rows}}</tbody>
</table></div>
{{/tables}}
</section>
{{/has_tables}}
{{#has_parameters}}
<section id="parameters">
<h2>Parameters</h2>
<div class="table-wrap"><table>
<thead><tr><th>Name</th><th>Value</th><th>Unit</th><th>Meaning</th><th>Set by</th></tr></thead>
<tbody>
{{#parameters}}<tr><td><code>{{name}}</code></td><td>{{value}}</td><td>{{unit}}</td><td>{{meaning}}</td><td>{{origin}}</td></tr>
{{/parameters}}</tbody>
</table></div>
</section>
{{/has_parameters}}
{{#has_provenance}}
<section id="provenance">
<h2>Provenance</h2>
<dl class="provenance">
{{#provenance}}<dt>{{key}}</dt><dd>{{value}}</dd>
{{/provenance}}</dl>
{{#has_inputs}}<div class="table-wrap"><table>
<caption>Input files</caption>
<thead><tr><th>Path</th><th>Bytes</th><th>FNV-1a 64</th></tr></thead>
<tbody>
{{#inputs}}<tr><td>{{path}}</td><td class="num">{{bytes}}</td><td><code>{{hash}}</code></td></tr>
{{/inputs}}</tbody>
</table></div>{{/has_inputs}}
</section>
{{/has_provenance}}
<section id="files">
<h2>Files</h2>
<ul class="files">
{{#files}}<li><a href="{{href}}">{{name}}</a> <span class="size">{{size}}</span></li>
{{/files}}</ul>
</section>
<footer class="muted"><p>Written by <code>studies report</code> from the files of this folder alone.</p></footer>
</body>
</html>
)html";

constexpr const char* kIndexPage = R"html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8"/>
<meta name="viewport" content="width=device-width, initial-scale=1"/>
<title>Study results</title>
<style>{{{style}}}</style>
</head>
<body>
<header>
<h1>Study results</h1>
<p class="muted">{{count}} result folders. Each card opens the study's page: its thesis comparison, plots, parameters and provenance.</p>
</header>
<main class="cards">
{{#studies}}<article class="card" id="study-{{anchor}}">
<h2><a href="{{href}}">{{name}}</a></h2>
{{#has_thumb}}<a href="{{href}}"><img class="thumb" src="{{thumb}}" alt="{{name}}: {{thumb_name}}"/></a>{{/has_thumb}}
{{#has_purpose}}<p>{{purpose}}</p>{{/has_purpose}}
{{#has_reproduces}}<p class="muted">Reproduces {{reproduces}}</p>{{/has_reproduces}}
{{#has_headline}}<p>Thesis comparison: <span class="{{headline_class}}">{{headline}}</span></p>{{/has_headline}}
</article>
{{/studies}}</main>
<footer class="muted"><p>Written by <code>studies report</code> from the result files alone.</p></footer>
</body>
</html>
)html";

// ---------------------------------------------------------------------------

std::string render(const char* page, const mu::data& data) {
  mu::mustache tmpl{std::string(page)};
  if (!tmpl.is_valid()) throw ComputationError("report template: " + tmpl.error_message());
  return tmpl.render(data);
}

/// Percent-encodes a relative path for an href/src (keeps '/', unreserved
/// characters and nothing else).
std::string urlPath(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

std::string humanBytes(std::uintmax_t n) {
  char buf[32];
  if (n < 1024) std::snprintf(buf, sizeof buf, "%ju B", n);
  else if (n < 1024 * 1024) std::snprintf(buf, sizeof buf, "%.1f KiB", n / 1024.0);
  else std::snprintf(buf, sizeof buf, "%.1f MiB", n / (1024.0 * 1024.0));
  return buf;
}

std::string percent(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * x);
  return buf;
}

std::string anchorOf(const std::string& s) {
  std::string a;
  for (unsigned char c : s) a += std::isalnum(c) ? static_cast<char>(c) : '-';
  return a;
}

/// A JSON value as one line of text for a table cell.
std::string jsonText(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "-";
  if (v.is_number_float()) return formatNumber(v.get<double>());
  if (v.is_array()) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ", ") + jsonText(e);
    return s;
  }
  return v.dump();
}


struct Comparison {
  mu::list rows;
  int numbers = 0, close = 0, fair = 0, far = 0, trends = 0, trends_held = 0;
  std::string headline() const {
    std::string s;
    if (numbers > 0)
      s = std::to_string(numbers) + (numbers == 1 ? " number: " : " numbers: ") + std::to_string(close) + " close, " +
          std::to_string(fair) + " fair, " + std::to_string(far) + " far";
    if (trends > 0)
      s += (s.empty() ? "" : "; ") + std::to_string(trends_held) + " of " + std::to_string(trends) +
           (trends == 1 ? " trend holds" : " trends hold");
    return s;
  }
  std::string headlineClass() const {
    if (far > 0 || trends_held < trends) return "far";
    return fair > 0 ? "fair" : "close";
  }
};

/// A value of thesis_comparison.csv as the report shows it (6 significant digits).
std::string shown(double x) {
  if (!std::isfinite(x)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

Comparison readComparison(const fs::path& file, const ReportThresholds& th) {
  Comparison c;
  for (const ThesisComparisonRow& row : readThesisComparison(file)) {
    mu::data r;
    r.set("item", row.item);
    r.set("thesis", shown(row.thesis_value));
    r.set("ours", shown(row.our_value));
    r.set("unit", row.unit);
    r.set("note", row.note);
    if (isTrend(row)) {
      const bool holds = row.our_value == row.thesis_value;
      ++c.trends;
      c.trends_held += holds;
      r.set("difference", holds ? "holds" : "does not hold");
      r.set("class", holds ? "close" : "far");
    } else {
      const double rel = relativeDifference(row.thesis_value, row.our_value);
      const std::string cls = differenceClass(rel, th);
      ++c.numbers;
      c.close += cls == "close";
      c.fair += cls == "fair";
      c.far += cls == "far";
      r.set("difference", std::isfinite(rel) ? percent(rel) : "-");
      r.set("class", cls);
    }
    c.rows.push_back(r);
  }
  return c;
}

/// A small CSV as a table (the first `max_rows` rows).
mu::data csvTable(const fs::path& file, const std::string& href, std::size_t max_rows) {
  const CsvTable t = CsvTable::read(file);
  mu::data d;
  d.set("file", file.filename().string());
  d.set("href", href);
  mu::list header;
  for (const auto& c : t.columns()) header.push_back(mu::data(c));
  d.set("header", header);
  mu::list rows;
  const std::size_t n = std::min(max_rows, t.rows().size());
  for (std::size_t i = 0; i < n; ++i) {
    mu::list cells;
    // Numbers to six significant digits for reading; the file linked in the
    // caption keeps every digit.
    for (const auto& f : t.rows()[i].fields) {
      double x = 0.0;
      char buf[32];
      if (parseNumber(f, x) && std::isfinite(x) && f.size() > 8) {
        std::snprintf(buf, sizeof buf, "%.6g", x);
        cells.push_back(mu::data(std::string(buf)));
      } else {
        cells.push_back(mu::data(f));
      }
    }
    rows.push_back(mu::data("cells", cells));
  }
  d.set("rows", rows);
  d.set("truncated", n < t.rows().size());
  d.set("shown", std::to_string(n));
  d.set("total", std::to_string(t.rows().size()));
  return d;
}

bool hasExtension(const fs::path& p, const char* ext) { return p.extension() == ext; }

bool isResultFile(const fs::path& p) {
  return hasExtension(p, ".json") || hasExtension(p, ".csv") || hasExtension(p, ".svg") || hasExtension(p, ".png");
}

/// What the index needs of a study folder.
struct StudyCard {
  std::string name, purpose, reproduces, thumb, thumb_name, headline, headline_class;
};

std::vector<fs::path> sortedFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

StudyCard writeStudyPage(const fs::path& dir, const ReportThresholds& th) {
  StudyCard card;
  card.name = dir.filename().string();
  const std::vector<fs::path> files = sortedFiles(dir);
  auto exists = [&](const std::string& name) { return fs::is_regular_file(dir / name); };

  mu::data page;
  page.set("style", kStyle);
  page.set("name", card.name);
  page.set("close_pct", formatNumber(100.0 * th.close));
  page.set("far_pct", formatNumber(100.0 * th.far));

  // meta.json: purpose, parameters (with units when the runner recorded
  // them), provenance.
  nlohmann::json meta;
  std::vector<std::string> plot_order;
  if (exists("meta.json")) {
    meta = readJsonFile(dir / "meta.json");
    card.name = meta.value("study", card.name);
    card.purpose = meta.value("purpose", "");
    card.reproduces = meta.value("reproduces", "");
    if (meta.contains("plots") && meta["plots"].is_array())
      for (const auto& p : meta["plots"])
        if (p.is_string()) plot_order.push_back(p.get<std::string>());
  }
  page.set("name", card.name);
  page.set("has_purpose", !card.purpose.empty());
  page.set("purpose", card.purpose);
  page.set("has_reproduces", !card.reproduces.empty() && card.reproduces != "-");
  page.set("reproduces", card.reproduces);

  mu::list params;
  if (meta.contains("parameters") && meta["parameters"].is_object()) {
    const nlohmann::json info = meta.value("parameter_info", nlohmann::json::object());
    for (const auto& [k, v] : meta["parameters"].items()) {
      mu::data r;
      r.set("name", k);
      r.set("value", jsonText(v));
      const nlohmann::json pi = info.contains(k) ? info[k] : nlohmann::json::object();
      r.set("unit", pi.value("unit", ""));
      r.set("meaning", pi.value("meaning", ""));
      r.set("origin", pi.value("origin", ""));
      params.push_back(r);
    }
  }
  page.set("has_parameters", !params.empty());
  page.set("parameters", params);

  mu::list prov, inputs;
  if (!meta.is_null()) {
    auto add = [&](const std::string& key, const std::string& value) {
      if (value.empty()) return;
      mu::data r;
      r.set("key", key);
      r.set("value", value);
      prov.push_back(r);
    };
    const nlohmann::json pv = meta.value("provenance", nlohmann::json::object());
    add("Version", pv.contains("version") ? jsonText(pv["version"]) : "");
    add("Started (UTC)", pv.contains("started_utc") ? jsonText(pv["started_utc"]) : "");
    add("Host", pv.contains("host") ? jsonText(pv["host"]) : "");
    if (meta.contains("wall_time_s") && meta["wall_time_s"].is_number()) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g s", meta["wall_time_s"].get<double>());
      add("Wall time", buf);
    }
    if (meta.contains("threads")) add("Threads", jsonText(meta["threads"]));
    if (meta.contains("mpi_ranks")) add("MPI ranks", jsonText(meta["mpi_ranks"]));
    if (meta.contains("points"))
      add("Points", jsonText(meta["points"]) + " (evaluated " + jsonText(meta.value("evaluated_points", nlohmann::json())) +
                        ", resumed " + jsonText(meta.value("resumed_points", nlohmann::json())) + ", failed " +
                        jsonText(meta.value("failed_points", nlohmann::json())) + ")");
    if (meta.contains("shard") && !meta["shard"].is_null()) add("Shard", jsonText(meta["shard"]));
    if (meta.contains("fingerprint")) add("Fingerprint", jsonText(meta["fingerprint"]));
    add("Dependencies", pv.contains("dependencies") ? jsonText(pv["dependencies"]) : "");
    const nlohmann::json in = meta.value("inputs", nlohmann::json::object());
    if (in.contains("command_line") && in["command_line"].is_array()) {
      std::string cmd;
      for (const auto& a : in["command_line"]) cmd += (cmd.empty() ? "" : " ") + jsonText(a);
      add("Command line", cmd);
    }
    if (in.contains("files") && in["files"].is_array())
      for (const auto& f : in["files"]) {
        mu::data r;
        r.set("path", f.contains("path") ? jsonText(f["path"]) : "");
        r.set("bytes", f.contains("bytes") ? jsonText(f["bytes"]) : "");
        r.set("hash", f.contains("fnv1a64") ? jsonText(f["fnv1a64"]) : "");
        inputs.push_back(r);
      }
  }
  page.set("has_provenance", !prov.empty());
  page.set("provenance", prov);
  page.set("has_inputs", !inputs.empty());
  page.set("inputs", inputs);

  // The thesis comparison.
  bool has_comparison = exists("thesis_comparison.csv");
  if (has_comparison) {
    const Comparison c = readComparison(dir / "thesis_comparison.csv", th);
    page.set("comparison", c.rows);
    card.headline = c.headline();
    card.headline_class = c.headlineClass();
    has_comparison = !c.rows.empty();
  }
  page.set("has_comparison", has_comparison);
  page.set("has_headline", !card.headline.empty());
  page.set("headline", card.headline);
  page.set("headline_class", card.headline_class);

  // Small CSVs as tables: every CSV but the results, the journals and the
  // comparison (shown above); the results file is linked below.
  mu::list tables;
  for (const auto& f : files) {
    const std::string n = f.filename().string();
    if (!hasExtension(f, ".csv") || n == "results.csv" || n == "thesis_comparison.csv" ||
        n.find(".journal") != std::string::npos || n.rfind("shard-", 0) == 0)
      continue;
    const CsvTable t = CsvTable::read(f);
    if (t.columns().size() > 24) continue;  // a data file, not key numbers: linked below
    tables.push_back(csvTable(f, urlPath(n), 40));
  }
  page.set("has_tables", !tables.empty());
  page.set("tables", tables);

  // Plots: meta.json's order, then any other SVG or PNG.
  std::vector<std::string> plots = plot_order;
  for (const auto& f : files)
    if (hasExtension(f, ".svg") || hasExtension(f, ".png")) {
      const std::string stem = f.stem().string();
      if (std::find(plots.begin(), plots.end(), stem) == plots.end()) plots.push_back(stem);
    }
  mu::list plot_list;
  int k = 0;
  for (const auto& stem : plots) {
    const bool svg = exists(stem + ".svg"), png = exists(stem + ".png");
    if (!svg && !png) continue;
    mu::data p;
    p.set("name", stem);
    p.set("anchor", anchorOf(stem));
    p.set("svg", svg ? inlineSvg(readTextFile(dir / (stem + ".svg")), "p" + std::to_string(k++) + "-") : "");
    p.set("png_only", !svg);
    p.set("png", urlPath(stem + ".png"));
    mu::list links;
    for (const char* ext : {".svg", ".png", ".dat", ".gp"})
      if (exists(stem + ext)) {
        mu::data l;
        l.set("href", urlPath(stem + ext));
        l.set("label", std::string(ext + 1));
        links.push_back(l);
      }
    p.set("links", links);
    plot_list.push_back(p);
    if (card.thumb.empty()) {
      card.thumb = stem + (svg ? ".svg" : ".png");
      card.thumb_name = stem;
    }
  }
  page.set("has_plots", !plot_list.empty());
  page.set("plots", plot_list);

  mu::list file_list;
  for (const auto& f : files) {
    const std::string n = f.filename().string();
    if (n == "report.html" || n == "run.lock" || n.find(".tmp") != std::string::npos) continue;
    mu::data r;
    r.set("name", n);
    r.set("href", urlPath(n));
    std::string size = humanBytes(fs::file_size(f));
    if (n == "results.csv") size += ", " + std::to_string(CsvTable::read(f).rows().size()) + " rows";
    r.set("size", size);
    file_list.push_back(r);
  }
  page.set("files", file_list);

  writeFileAtomic(dir / "report.html", render(kStudyPage, page));
  return card;
}

}  // namespace

std::string differenceClass(double rel, const ReportThresholds& th) {
  if (!std::isfinite(rel)) return "na";
  const double a = std::abs(rel);
  return a < th.close ? "close" : a < th.far ? "fair" : "far";
}

std::string inlineSvg(const std::string& svg, const std::string& prefix) {
  std::string s = svg;
  // Drop the XML prolog and a DOCTYPE: neither may appear inside HTML.
  static const std::regex prolog(R"(<\?xml[^>]*\?>)"), doctype(R"(<!DOCTYPE[^>]*>)");
  s = std::regex_replace(s, prolog, "");
  s = std::regex_replace(s, doctype, "");
  static const std::regex id(R"((\sid=)(['"])([^'"]+)\2)"), href(R"((href=)(['"])#([^'"]+)\2)"),
      url(R"(url\(#([^)]+)\))");
  s = std::regex_replace(s, id, "$1$2" + prefix + "$3$2");
  s = std::regex_replace(s, href, "$1$2#" + prefix + "$3$2");
  s = std::regex_replace(s, url, "url(#" + prefix + "$1)");
  const auto first = s.find_first_not_of(" \t\r\n");
  return first == std::string::npos ? std::string() : s.substr(first);
}

std::vector<fs::path> writeResultsReport(const fs::path& results_dir, const ReportThresholds& th) {
  std::error_code ec;
  if (!fs::is_directory(results_dir, ec))
    throw InputError(results_dir.string(), 0, "", "is not a directory (give the results folder of a run)");
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(results_dir)) {
    if (!e.is_directory()) continue;
    bool results = false;
    for (const auto& f : fs::directory_iterator(e.path())) results = results || (f.is_regular_file() && isResultFile(f.path()));
    if (results) dirs.push_back(e.path());
  }
  std::sort(dirs.begin(), dirs.end());

  std::vector<fs::path> pages{results_dir / "index.html"};
  mu::list studies;
  for (const auto& d : dirs) {
    const StudyCard c = writeStudyPage(d, th);
    pages.push_back(d / "report.html");
    const std::string folder = d.filename().string();
    mu::data s;
    s.set("name", c.name);
    s.set("anchor", anchorOf(folder));
    s.set("href", urlPath(folder + "/report.html"));
    s.set("has_thumb", !c.thumb.empty());
    s.set("thumb", urlPath(folder + "/" + c.thumb));
    s.set("thumb_name", c.thumb_name);
    s.set("has_purpose", !c.purpose.empty());
    s.set("purpose", c.purpose);
    s.set("has_reproduces", !c.reproduces.empty() && c.reproduces != "-");
    s.set("reproduces", c.reproduces);
    s.set("has_headline", !c.headline.empty());
    s.set("headline", c.headline);
    s.set("headline_class", c.headline_class);
    studies.push_back(s);
  }
  mu::data index;
  index.set("style", kStyle);
  index.set("count", std::to_string(dirs.size()));
  index.set("studies", studies);
  writeFileAtomic(results_dir / "index.html", render(kIndexPage, index));
  return pages;
}

}  // namespace rover::study
