#pragma once
/// \file SeededRandom.hpp
/// Reproducible random numbers for multi-start points and synthetic noise.
/// std::mt19937_64's output sequence is fixed by the C++ standard, but the
/// std:: distributions are implementation-defined; the uniform and normal
/// variates here are computed from the engine's raw output so that a seed
/// gives the same numbers with every standard library (the data set in
/// data/experiments/ depends on it).

#include <cstdint>
#include <random>

namespace rover::ident {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : engine_(seed) {}

  /// Uniform on [0, 1): the top 53 bits of one engine output.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform on [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal by the Box-Muller transform (two variates per pair of
  /// uniforms; the second is kept for the next call).
  double normal();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace rover::ident
