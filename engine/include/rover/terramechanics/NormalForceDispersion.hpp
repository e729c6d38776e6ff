#pragma once
/// \file NormalForceDispersion.hpp
/// Normal force dispersion eta (Eq. 4.2): the standard deviation of the wheel
/// normal forces about their mean (Eq. 4.3).

#include <vector>

namespace rover::terra {

enum class DispersionForm {
  Population,  ///< divide by p (Eq. 4.2, the thesis's definition)
  Sample,      ///< divide by p - 1
};

/// eta of the normal forces [N]. Empty input gives 0; the sample form of a
/// single force is 0.
double normalForceDispersion(const std::vector<double>& normal_forces,
                             DispersionForm form = DispersionForm::Population);

}  // namespace rover::terra
