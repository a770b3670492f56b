// Portable seeded draws (uniform, normal, unit vectors, rotations).
#include "collection/internal/random.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace cmaps::collection_internal {

uint64_t MixSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed ^ (stream * 0x9E3779B97F4A7C15ULL);
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double Random::Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double Random::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

double Random::Normal() {
  const double u1 = 1.0 - Uniform();  // (0, 1]
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

int Random::UniformInt(int n) { return std::min(n - 1, static_cast<int>(Uniform() * n)); }

Eigen::Vector3d Random::UnitVector() {
  for (;;) {
    const Eigen::Vector3d v(Normal(), Normal(), Normal());
    const double norm = v.norm();
    if (norm > 1e-9) return v / norm;
  }
}

Eigen::Matrix3d Random::Rotation() {
  for (;;) {
    Eigen::Quaterniond q(Normal(), Normal(), Normal(), Normal());
    if (q.norm() > 1e-9) return q.normalized().toRotationMatrix();
  }
}

}  // namespace cmaps::collection_internal
