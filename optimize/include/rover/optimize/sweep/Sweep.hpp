#pragma once
/// \file Sweep.hpp
/// A parameter sweep expanded to a fixed list of points over named parameters.
///
/// Every sweep (full-factorial grid, explicit list, 1-D range, Latin hypercube,
/// or a product of those) is expanded once into a table of size() points by
/// names().size() values. Point ids are 0..size()-1 in expansion order; they are
/// stable: the same definition always gives the same ids, values and seeds, on
/// every platform (the Latin hypercube uses its own splitmix64 stream, not the
/// implementation-defined <random> distributions).
///
/// Memory: one Value (40 bytes) per parameter per point; a million points over
/// five parameters is 200 MB, so sweeps are meant for up to about 10^6 points.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace rover::opt {

/// The value of one swept parameter at one point: a number (SI) or a text (a
/// soil name, a model name).
using Value = std::variant<double, std::string>;

/// One named parameter with its list of values.
struct Dimension {
  std::string name;
  std::vector<Value> values;
};

/// A dimension of numbers.
Dimension numbers(std::string name, const std::vector<double>& values);
/// A dimension of texts.
Dimension texts(std::string name, const std::vector<std::string>& values);
/// `count` values evenly spaced from `first` to `last`, both included
/// (count == 1 gives `first`). The end points are exact. Throws InputError
/// (naming the dimension) when count == 0 or an end point is not finite.
Dimension linspace(std::string name, double first, double last, std::size_t count);

/// first, first + step, ..., `count` values, each rounded to 1e-9 so that
/// a decimal grid reads as written (0.1 * 3 gives 0.3, not
/// 0.30000000000000004) in parameter defaults and results files.
std::vector<double> decimalSteps(double first, double step, std::size_t count);

/// Bounds [lower, upper] of one Latin-hypercube dimension.
struct Interval {
  std::string name;
  double lower = 0.0;
  double upper = 1.0;
};

/// Bijective 64-bit mixer (the splitmix64 finalizer with its increment): the
/// seed derivations of this file are built from it.
std::uint64_t splitmix64(std::uint64_t x);

/// Seed of point `id` of a study seeded with `study_seed`:
/// splitmix64(splitmix64(study_seed) ^ id). Distinct ids give distinct seeds
/// (splitmix64 is a bijection); the value does not depend on thread, shard or
/// rank, so a stochastic evaluation is reproducible point by point.
std::uint64_t pointSeed(std::uint64_t study_seed, std::uint64_t id);

/// A small deterministic generator for evaluators (Vigna's splitmix64
/// stream): the same numbers on every platform and compiler.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform integer in [0, n) without modulo bias; n > 0.
  std::uint64_t below(std::uint64_t n);

 private:
  std::uint64_t state_;
};

class Sweep;

/// One point of a sweep: a view into the sweep (which must outlive it), its id
/// and its seed.
class Point {
 public:
  Point(const Sweep& sweep, std::size_t id, std::uint64_t seed) : sweep_(&sweep), id_(id), seed_(seed) {}
  std::size_t id() const { return id_; }
  std::uint64_t seed() const { return seed_; }
  /// The number of parameter `name`; throws rover::Error if there is no such
  /// parameter or it holds a text.
  double number(std::string_view name) const;
  /// The text of parameter `name`; throws rover::Error likewise.
  const std::string& text(std::string_view name) const;
  /// Value of the k-th parameter (in Sweep::names() order).
  const Value& value(std::size_t k) const;
  const Sweep& sweep() const { return *sweep_; }

 private:
  const Sweep* sweep_;
  std::size_t id_;
  std::uint64_t seed_;
};

/// A fixed list of points over named parameters.
class Sweep {
 public:
  /// The empty sweep (no parameter, no point).
  Sweep() = default;

  /// Full-factorial grid: every combination, the last dimension varying
  /// fastest (the order of nested loops written in declaration order).
  /// A grid of no dimension has one point with no parameter.
  /// Throws InputError on a dimension without values or a repeated name.
  static Sweep grid(std::vector<Dimension> dimensions);
  /// The 1-D range linspace(name, first, last, count) as a sweep.
  static Sweep range(std::string name, double first, double last, std::size_t count);
  /// Explicit list: points[k] holds the values of point k in `names` order.
  /// Throws InputError when a point has the wrong number of values.
  static Sweep list(std::vector<std::string> names, std::vector<std::vector<Value>> points);
  /// Latin hypercube of `count` points: each dimension's interval is cut into
  /// `count` equal strata and every stratum holds exactly one point. Built from
  /// SplitMix64(seed): for each dimension in turn, a Fisher-Yates permutation of
  /// the strata, then one uniform offset per point inside its stratum.
  /// Throws InputError on count == 0 or an interval with !(lower < upper).
  static Sweep latinHypercube(std::vector<Interval> dimensions, std::size_t count, std::uint64_t seed);
  /// Cartesian product: every point of `outer` combined with every point of
  /// `inner`, inner varying fastest; names are outer's then inner's (must be
  /// distinct).
  static Sweep product(const Sweep& outer, const Sweep& inner);

  const std::vector<std::string>& names() const { return names_; }
  std::size_t size() const { return size_; }
  /// Index of parameter `name` in names(); throws rover::Error if absent.
  std::size_t index(std::string_view name) const;
  /// Value of parameter k at point id (no bounds check beyond the vector's).
  const Value& value(std::size_t id, std::size_t k) const { return values_[id * names_.size() + k]; }
  /// Point `id` with the seed pointSeed(study_seed, id).
  Point point(std::size_t id, std::uint64_t study_seed) const { return Point(*this, id, pointSeed(study_seed, id)); }

 private:
  std::vector<std::string> names_;
  std::vector<Value> values_;  // row-major: size_ rows of names_.size() values
  std::size_t size_ = 0;
};

}  // namespace rover::opt
