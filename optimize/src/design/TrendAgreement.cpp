#include "rover/optimize/design/TrendAgreement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "rover/optimize/design/RankCorrelation.hpp"

namespace rover::opt {

std::vector<TrendAgreementRow> trendAgreement(const CsvTable& results, const std::string& group_column,
                                              const std::vector<TrendPair>& pairs) {
  const std::size_t gcol = results.column(group_column);
  const std::size_t scol = results.column("status");
  std::vector<std::string> groups;
  std::map<std::string, std::vector<const CsvRow*>> rows;
  for (const CsvRow& row : results.rows()) {
    if (row.fields[scol] != "ok") continue;
    const std::string& g = row.fields[gcol];
    if (!rows.count(g)) groups.push_back(g);
    rows[g].push_back(&row);
  }
  std::vector<TrendAgreementRow> out;
  for (const std::string& g : groups) {
    for (const TrendPair& p : pairs) {
      const std::size_t ic = results.column(p.indicator), qc = results.column(p.quantity);
      std::vector<double> x, y;
      for (const CsvRow* r : rows[g]) {
        x.push_back(results.number(*r, ic));
        y.push_back(results.number(*r, qc));
      }
      out.push_back({g, p.name, p.indicator, p.quantity, x.size(), spearman(x, y)});
    }
  }
  return out;
}

std::vector<std::string> groupsOf(const CsvTable& results, const std::string& group_column) {
  const std::size_t gcol = results.column(group_column);
  const std::size_t scol = results.column("status");
  std::vector<std::string> groups;
  for (const CsvRow& row : results.rows())
    if (row.fields[scol] == "ok" && std::find(groups.begin(), groups.end(), row.fields[gcol]) == groups.end())
      groups.push_back(row.fields[gcol]);
  return groups;
}

XY seriesOf(const CsvTable& results, const std::string& group_column, const std::string& group, const std::string& x,
            const std::string& y) {
  const std::size_t scol = results.column("status");
  const std::size_t xc = results.column(x), yc = results.column(y);
  const std::size_t gcol = group_column.empty() ? 0 : results.column(group_column);
  std::vector<std::pair<double, double>> pts;
  for (const CsvRow& row : results.rows()) {
    if (row.fields[scol] != "ok") continue;
    if (!group_column.empty() && row.fields[gcol] != group) continue;
    pts.emplace_back(results.number(row, xc), results.number(row, yc));
  }
  std::sort(pts.begin(), pts.end());
  XY out;
  for (const auto& [a, b] : pts) {
    out.x.push_back(a);
    out.y.push_back(b);
  }
  return out;
}

double zeroCrossing(const XY& xy, bool log_x) {
  for (std::size_t k = 1; k < xy.x.size(); ++k) {
    const double y0 = xy.y[k - 1], y1 = xy.y[k];
    if (y0 == 0.0) return xy.x[k - 1];
    if ((y0 < 0.0) != (y1 < 0.0) || y1 == 0.0) {
      const double w = y0 / (y0 - y1);
      if (log_x) return std::exp(std::log(xy.x[k - 1]) + w * (std::log(xy.x[k]) - std::log(xy.x[k - 1])));
      return xy.x[k - 1] + w * (xy.x[k] - xy.x[k - 1]);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::string trendAgreementCsv(const std::vector<TrendAgreementRow>& rows, const std::string& group_column) {
  std::ostringstream o;
  writeCsvRow(o, {csvField(group_column), "pair", "indicator", "quantity", "points", "spearman"});
  for (const auto& r : rows)
    writeCsvRow(o, {csvField(r.group), csvField(r.pair), csvField(r.indicator), csvField(r.quantity),
                    std::to_string(r.points), formatNumber(r.spearman)});
  return o.str();
}

}  // namespace rover::opt
