#include "rover/optimize/sweep/Sweep.hpp"

#include <cmath>
#include <numeric>
#include <set>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::opt {

Dimension numbers(std::string name, const std::vector<double>& values) {
  return {std::move(name), std::vector<Value>(values.begin(), values.end())};
}

Dimension texts(std::string name, const std::vector<std::string>& values) {
  return {std::move(name), std::vector<Value>(values.begin(), values.end())};
}

std::vector<double> decimalSteps(double first, double step, std::size_t count) {
  std::vector<double> v;
  v.reserve(count);
  for (std::size_t k = 0; k < count; ++k)
    v.push_back(std::round((first + static_cast<double>(k) * step) * 1e9) / 1e9);
  return v;
}

Dimension linspace(std::string name, double first, double last, std::size_t count) {
  if (count == 0) throw InputError("sweep dimension '" + name + "': a range needs at least one value");
  if (!std::isfinite(first) || !std::isfinite(last))
    throw InputError("sweep dimension '" + name + "': range end points must be finite");
  Dimension d{std::move(name), {}};
  d.values.reserve(count);
  if (count == 1) {
    d.values.emplace_back(first);
    return d;
  }
  const double n = static_cast<double>(count - 1);
  for (std::size_t k = 0; k < count; ++k) {
    // Interpolating from both ends makes first and last exact.
    const double t = static_cast<double>(k) / n;
    d.values.emplace_back(k + 1 == count ? last : first * (1.0 - t) + last * t);
  }
  return d;
}

std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t pointSeed(std::uint64_t study_seed, std::uint64_t id) { return splitmix64(splitmix64(study_seed) ^ id); }

std::uint64_t SplitMix64::next() {
  const std::uint64_t out = splitmix64(state_);
  state_ += 0x9E3779B97F4A7C15ULL;
  return out;
}

double SplitMix64::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

std::uint64_t SplitMix64::below(std::uint64_t n) {
  // Rejection of the incomplete top block keeps every residue equally likely.
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x;
  do {
    x = next();
  } while (x >= limit);
  return x % n;
}

namespace {
const Value& lookup(const Sweep& sweep, std::size_t id, std::string_view name) {
  return sweep.value(id, sweep.index(name));
}

void requireDistinct(const std::vector<std::string>& names) {
  std::set<std::string_view> seen;
  for (const auto& n : names) {
    if (n.empty()) throw InputError("sweep: a parameter name is empty");
    if (!seen.insert(n).second) throw InputError("sweep: parameter '" + n + "' appears twice");
  }
}
}  // namespace

double Point::number(std::string_view name) const {
  const Value& v = lookup(*sweep_, id_, name);
  if (const double* x = std::get_if<double>(&v)) return *x;
  throw Error("sweep parameter '" + std::string(name) + "' holds a text, not a number");
}

const std::string& Point::text(std::string_view name) const {
  const Value& v = lookup(*sweep_, id_, name);
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  throw Error("sweep parameter '" + std::string(name) + "' holds a number, not a text");
}

const Value& Point::value(std::size_t k) const { return sweep_->value(id_, k); }

std::size_t Sweep::index(std::string_view name) const {
  for (std::size_t k = 0; k < names_.size(); ++k)
    if (names_[k] == name) return k;
  throw Error("sweep has no parameter '" + std::string(name) + "'");
}

Sweep Sweep::grid(std::vector<Dimension> dimensions) {
  Sweep s;
  for (const auto& d : dimensions) {
    if (d.values.empty()) throw InputError("sweep dimension '" + d.name + "' has no values");
    s.names_.push_back(d.name);
  }
  requireDistinct(s.names_);
  s.size_ = 1;
  for (const auto& d : dimensions) s.size_ *= d.values.size();
  const std::size_t nd = dimensions.size();
  s.values_.reserve(s.size_ * nd);
  std::vector<std::size_t> idx(nd, 0);
  for (std::size_t p = 0; p < s.size_; ++p) {
    for (std::size_t k = 0; k < nd; ++k) s.values_.push_back(dimensions[k].values[idx[k]]);
    for (std::size_t k = nd; k-- > 0;) {  // odometer, last dimension fastest
      if (++idx[k] < dimensions[k].values.size()) break;
      idx[k] = 0;
    }
  }
  return s;
}

Sweep Sweep::range(std::string name, double first, double last, std::size_t count) {
  return grid({linspace(std::move(name), first, last, count)});
}

Sweep Sweep::list(std::vector<std::string> names, std::vector<std::vector<Value>> points) {
  requireDistinct(names);
  Sweep s;
  s.names_ = std::move(names);
  s.size_ = points.size();
  s.values_.reserve(s.size_ * s.names_.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (points[p].size() != s.names_.size())
      throw InputError("sweep list: point " + std::to_string(p) + " has " + std::to_string(points[p].size()) +
                       " values for " + std::to_string(s.names_.size()) + " parameters");
    for (auto& v : points[p]) s.values_.push_back(std::move(v));
  }
  return s;
}

Sweep Sweep::latinHypercube(std::vector<Interval> dimensions, std::size_t count, std::uint64_t seed) {
  if (count == 0) throw InputError("Latin hypercube: the number of points must be positive");
  Sweep s;
  for (const auto& d : dimensions) {
    if (!std::isfinite(d.lower) || !std::isfinite(d.upper) || !(d.lower < d.upper))
      throw InputError("Latin hypercube dimension '" + d.name + "': need finite lower < upper, got [" +
                       formatNumber(d.lower) + ", " + formatNumber(d.upper) + "]");
    s.names_.push_back(d.name);
  }
  requireDistinct(s.names_);
  const std::size_t nd = dimensions.size();
  s.size_ = count;
  s.values_.assign(count * nd, Value(0.0));
  SplitMix64 rng(seed);
  std::vector<std::size_t> perm(count);
  for (std::size_t k = 0; k < nd; ++k) {
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    for (std::size_t i = count - 1; i > 0; --i) std::swap(perm[i], perm[rng.below(i + 1)]);
    const double lo = dimensions[k].lower, width = dimensions[k].upper - dimensions[k].lower;
    for (std::size_t p = 0; p < count; ++p) {
      const double u = (static_cast<double>(perm[p]) + rng.uniform()) / static_cast<double>(count);
      s.values_[p * nd + k] = lo + width * u;
    }
  }
  return s;
}

Sweep Sweep::product(const Sweep& outer, const Sweep& inner) {
  Sweep s;
  s.names_ = outer.names_;
  s.names_.insert(s.names_.end(), inner.names_.begin(), inner.names_.end());
  requireDistinct(s.names_);
  s.size_ = outer.size_ * inner.size_;
  s.values_.reserve(s.size_ * s.names_.size());
  for (std::size_t a = 0; a < outer.size_; ++a)
    for (std::size_t b = 0; b < inner.size_; ++b) {
      for (std::size_t k = 0; k < outer.names_.size(); ++k) s.values_.push_back(outer.value(a, k));
      for (std::size_t k = 0; k < inner.names_.size(); ++k) s.values_.push_back(inner.value(b, k));
    }
  return s;
}

}  // namespace rover::opt
