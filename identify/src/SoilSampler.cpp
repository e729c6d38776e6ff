#include "rover/identify/SoilSampler.hpp"

#include <boost/math/distributions/normal.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/identify/SeededRandom.hpp"
#include "rover/terramechanics/SoilFile.hpp"

namespace rover::ident {

namespace {

// Batch seeds: one mixed stream per batch, so batch b does not depend on how
// many numbers batch b - 1 used (splitmix64 finalizer).
std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

void checkUncertainty(const SoilUncertainty& u) {
  const auto p = static_cast<Eigen::Index>(u.parameters.size());
  if (p == 0) throw InputError(u.source + ": no freed parameter to sample");
  if (u.mean.size() != p || u.covariance.rows() != p || u.covariance.cols() != p ||
      u.bounds.size() != u.parameters.size())
    throw InputError(u.source + ": mean, covariance and bounds must have one entry per parameter");
  for (Eigen::Index i = 0; i < p; ++i) {
    if (!std::isfinite(u.mean[i])) throw InputError(u.source + ": estimate of " + parameterName(u.parameters[i]) + " is not finite");
    for (Eigen::Index j = 0; j < p; ++j) {
      if (!std::isfinite(u.covariance(i, j)))
        throw InputError(u.source + ": field 'covariance_matrix': entry not finite");
      const double scale = std::sqrt(std::abs(u.covariance(i, i) * u.covariance(j, j)));
      if (std::abs(u.covariance(i, j) - u.covariance(j, i)) > 1e-9 * scale)
        throw InputError(u.source + ": field 'covariance_matrix': not symmetric");
    }
  }
}

}  // namespace

SoilUncertainty uncertaintyFromFit(const FitResult& fit) {
  SoilUncertainty u;
  u.source = "fit";
  u.nominal = fit.soil;
  if (!fit.covariance_ok || fit.covariance_si.rows() != static_cast<Eigen::Index>(fit.parameters.size()))
    throw InputError("fit: no covariance (the identification could not compute one): nothing to sample");
  if (!fit.confounded.empty())
    throw InputError("fit: confounded parameters (" + fit.confounded.front() +
                     ", ...): their confidence region is unbounded, fix them in the prior instead");
  u.mean.resize(static_cast<Eigen::Index>(fit.parameters.size()));
  for (std::size_t k = 0; k < fit.parameters.size(); ++k) {
    u.parameters.push_back(fit.parameters[k].parameter);
    u.mean[static_cast<Eigen::Index>(k)] = fit.parameters[k].estimate;
    u.bounds.push_back(fit.parameters[k].bounds);
  }
  u.covariance = fit.covariance_si;
  checkUncertainty(u);
  return u;
}

SoilUncertainty readSoilUncertainty(const std::filesystem::path& path) {
  std::filesystem::path fit_file = path;
  if (std::filesystem::is_directory(path)) fit_file = path / "fit.json";
  if (!std::filesystem::is_regular_file(fit_file))
    throw InputError(fit_file.string() + ": no such file (identify_soil's fit.json, or the directory holding it)");
  const std::filesystem::path soil_file = fit_file.parent_path() / "soil.toml";
  if (!std::filesystem::is_regular_file(soil_file))
    throw InputError(soil_file.string() + ": no such file (the identified soil written beside fit.json)");
  SoilUncertainty u;
  u.source = fit_file.string();
  u.nominal = terra::loadSoil(soil_file);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readTextFile(fit_file));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(u.source + ": not JSON (" + std::string(e.what()) + ")");
  }
  auto field = [&](const std::string& what) { return InputError(u.source + ": field '" + what + "': missing or malformed"); };
  try {
    const auto& cm = j.at("covariance_matrix");
    if (cm.is_null())
      throw InputError(u.source + ": field 'covariance_matrix': null (no covariance, or a fit.json older than the "
                                  "matrix): re-run identify_soil");
    const auto& names = cm.at("parameter_names");
    const auto& m = cm.at("matrix");
    const auto p = static_cast<Eigen::Index>(names.size());
    if (p == 0 || static_cast<Eigen::Index>(m.size()) != p) throw field("covariance_matrix");
    if (!j.at("confounded").empty())
      throw InputError(u.source + ": field 'confounded': confounded parameters have no bounded region to sample");
    u.mean.resize(p);
    u.covariance.resize(p, p);
    for (Eigen::Index i = 0; i < p; ++i) {
      const std::string name = names[static_cast<std::size_t>(i)].get<std::string>();
      const SoilParameter q = parseParameterList(name, "covariance_matrix.parameter_names").front();
      u.parameters.push_back(q);
      const auto& e = j.at("parameters").at(name);
      u.mean[i] = e.at("estimate").get<double>();
      const auto& b = e.at("bounds");
      u.bounds.push_back({b.at(0).get<double>(), b.at(1).get<double>()});
      validateBounds(q, u.bounds.back(), u.source + ": parameters." + name + ".bounds");
      const auto& row = m[static_cast<std::size_t>(i)];
      if (static_cast<Eigen::Index>(row.size()) != p) throw field("covariance_matrix");
      for (Eigen::Index k = 0; k < p; ++k) u.covariance(i, k) = row[static_cast<std::size_t>(k)].get<double>();
      // The identified soil and fit.json must belong together.
      const double in_soil = parameterValue(u.nominal, q);
      if (std::abs(in_soil - u.mean[i]) > 1e-9 * std::max(std::abs(in_soil), std::abs(u.mean[i])))
        throw InputError(soil_file.string() + ": field '" + name + "': " + formatNumber(in_soil) +
                         " differs from the estimate in fit.json (" + formatNumber(u.mean[i]) + ")");
    }
  } catch (const nlohmann::json::exception&) {
    throw field("covariance_matrix");
  }
  checkUncertainty(u);
  return u;
}

std::vector<Eigen::VectorXd> latinHypercubeNormal(std::size_t n, int p, std::uint64_t seed) {
  SeededRandom rng(seed);
  const boost::math::normal standard;
  std::vector<Eigen::VectorXd> z(n, Eigen::VectorXd(p));
  std::vector<std::size_t> perm(n);
  for (int j = 0; j < p; ++j) {
    for (std::size_t k = 0; k < n; ++k) perm[k] = k;
    for (std::size_t k = n; k > 1; --k) {  // Fisher-Yates
      const auto r = static_cast<std::size_t>(rng.uniform() * static_cast<double>(k));
      std::swap(perm[k - 1], perm[std::min(r, k - 1)]);
    }
    for (std::size_t k = 0; k < n; ++k) {
      // u in the open stratum (perm/n, (perm+1)/n): the quantile stays finite.
      double u = (static_cast<double>(perm[k]) + rng.uniform()) / static_cast<double>(n);
      u = std::clamp(u, 1e-300, 1.0 - 1e-16);
      z[k][j] = boost::math::quantile(standard, u);
    }
  }
  return z;
}

SoilSamples sampleSoils(const SoilUncertainty& u, const SamplerOptions& options) {
  checkUncertainty(u);
  if (options.samples < 1 || options.samples > 1000000)
    throw InputError("samples: must be in [1, 1e6], got " + std::to_string(options.samples));
  if (!(std::isfinite(options.covariance_scale) && options.covariance_scale > 0.0))
    throw InputError("covariance_scale: must be finite and > 0, got " + formatNumber(options.covariance_scale));
  const int p = static_cast<int>(u.parameters.size());
  std::vector<ParameterBounds> box = u.bounds;
  for (const auto& [q, b] : options.bounds) {
    const auto it = std::find(u.parameters.begin(), u.parameters.end(), q);
    if (it == u.parameters.end())
      throw InputError(std::string("bounds: ") + parameterName(q) + " is not a sampled parameter");
    validateBounds(q, b, "bounds");
    box[static_cast<std::size_t>(it - u.parameters.begin())] = b;
  }

  const Eigen::MatrixXd sigma = options.covariance_scale * u.covariance;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sigma);
  if (eig.info() != Eigen::Success) throw ComputationError(u.source + ": eigen-decomposition of the covariance failed");
  Eigen::VectorXd lambda = eig.eigenvalues();
  const double largest = std::max(lambda.maxCoeff(), 0.0);
  for (int k = 0; k < p; ++k) {
    if (lambda[k] < -1e-10 * largest)
      throw InputError(u.source + ": field 'covariance_matrix': not positive semi-definite (eigenvalue " +
                       formatNumber(lambda[k]) + ")");
    lambda[k] = std::max(lambda[k], 0.0);
  }
  // Principal axes scaled by their standard deviations: p = mu + A z.
  const Eigen::MatrixXd A = eig.eigenvectors() * lambda.cwiseSqrt().asDiagonal();

  SoilSamples out;
  out.parameters = u.parameters;
  const std::size_t n = options.samples;
  std::size_t drawn = 0;
  while (out.values.size() < n) {
    if (drawn >= 1000 * n && out.values.size() * 1000 < drawn)
      throw ComputationError(u.source + ": the truncation bounds accept " + std::to_string(out.values.size()) +
                             " of " + std::to_string(drawn) + " points of the confidence region; widen them");
    const auto z = latinHypercubeNormal(n, p, mixSeed(options.seed + static_cast<std::uint64_t>(out.batches)));
    ++out.batches;
    for (const auto& zk : z) {
      ++drawn;
      if (out.values.size() >= n) break;
      const Eigen::VectorXd x = u.mean + A * zk;
      bool inside = true;
      for (int j = 0; j < p && inside; ++j)
        inside = x[j] >= box[static_cast<std::size_t>(j)].lower && x[j] <= box[static_cast<std::size_t>(j)].upper;
      terra::Soil s = u.nominal;
      for (int j = 0; j < p && inside; ++j) setParameterValue(s, u.parameters[static_cast<std::size_t>(j)], x[j]);
      if (inside) {
        try {
          terra::validateSoil(s, "sample");
        } catch (const InputError&) {
          inside = false;  // physically inadmissible: part of the truncation
        }
      }
      if (!inside) {
        ++out.rejected;
        continue;
      }
      out.values.push_back(x);
      out.soils.push_back(s);
    }
  }
  return out;
}

void writeSampleSoils(const std::filesystem::path& dir, const SoilSamples& s, const SoilUncertainty& u,
                      const SamplerOptions& options) {
  std::filesystem::create_directories(dir);
  for (std::size_t k = 0; k < s.soils.size(); ++k) {
    char name[48];  // "sample_" + up to 20 digits + ".toml"
    std::snprintf(name, sizeof name, "sample_%04zu.toml", k);
    std::ostringstream c;
    c << "Sample " << k << " of " << s.soils.size() << " from the confidence region of " << u.source
      << "\n(SoilSampler: Latin hypercube in the principal axes, seed " << options.seed << ", covariance x "
      << formatNumber(options.covariance_scale) << ")\n";
    for (std::size_t j = 0; j < s.parameters.size(); ++j)
      c << parameterName(s.parameters[j]) << " = " << formatNumber(s.values[k][static_cast<Eigen::Index>(j)]) << ' '
        << parameterUnit(s.parameters[j]) << (j + 1 < s.parameters.size() ? "\n" : "");
    terra::Soil soil = s.soils[k];
    soil.name = u.nominal.name + " sample " + std::to_string(k);
    terra::saveSoil(dir / name, soil, c.str());
  }
}

}  // namespace rover::ident
