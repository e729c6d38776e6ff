#pragma once
/// \file TrendAgreement.hpp
/// "The trends agree regardless of soil" as a number (thesis Section 3.4.3):
/// for each soil (or any other group), Spearman's rank correlation between an
/// observative indicator and the predictive quantity it stands for, over the
/// points of a sweep (RankCorrelation.hpp).
///
/// Works on a results table of the study framework (columns id, ...,
/// status, outputs...): only rows with status "ok" count.

#include <string>
#include <vector>

#include "rover/core/Csv.hpp"

namespace rover::opt {

/// One indicator-quantity pair, both columns of the results table.
struct TrendPair {
  std::string name;       ///< e.g. "front tangential"
  std::string indicator;  ///< column of the observative indicator
  std::string quantity;   ///< column of the predictive quantity
};

struct TrendAgreementRow {
  std::string group;      ///< value of the group column (a soil)
  std::string pair;       ///< TrendPair::name
  std::string indicator;
  std::string quantity;
  std::size_t points = 0; ///< rows of the group with status ok
  double spearman = 0.0;  ///< NaN when undefined (constant column, < 2 points)
};

/// One row per (group, pair), groups in order of first appearance. Throws
/// InputError for a missing column or a non-numeric value (naming the line).
std::vector<TrendAgreementRow> trendAgreement(const CsvTable& results, const std::string& group_column,
                                              const std::vector<TrendPair>& pairs);

/// Values of `group_column` among the ok rows, in order of first appearance.
std::vector<std::string> groupsOf(const CsvTable& results, const std::string& group_column);

/// The (x, y) values of the ok rows whose `group_column` is `group` (all ok
/// rows when group_column is empty), sorted by x.
struct XY {
  std::vector<double> x, y;
};
XY seriesOf(const CsvTable& results, const std::string& group_column, const std::string& group,
            const std::string& x, const std::string& y);

/// The first x at which y changes sign, by linear interpolation (in ln x when
/// log_x); NaN when y keeps its sign.
double zeroCrossing(const XY& xy, bool log_x = false);

/// The rows as CSV text with header
/// `<group_column>,pair,indicator,quantity,points,spearman`.
std::string trendAgreementCsv(const std::vector<TrendAgreementRow>& rows, const std::string& group_column);

}  // namespace rover::opt
