#include "rover/terramechanics/NormalForceDispersion.hpp"

#include <cmath>

namespace rover::terra {

double normalForceDispersion(const std::vector<double>& f, DispersionForm form) {
  const std::size_t p = f.size();
  if (p == 0 || (form == DispersionForm::Sample && p < 2)) return 0.0;
  double mu = 0.0;
  for (double x : f) mu += x;
  mu /= static_cast<double>(p);  // Eq. (4.3)
  double ss = 0.0;
  for (double x : f) ss += (x - mu) * (x - mu);
  const double denom = form == DispersionForm::Population ? static_cast<double>(p) : static_cast<double>(p - 1);
  return std::sqrt(ss / denom);  // Eq. (4.2)
}

}  // namespace rover::terra
