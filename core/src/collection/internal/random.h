// A seeded random source for the default collection whose draws are defined by this
// file alone (std::mt19937_64 is specified bit for bit; the std distributions are
// not), so a seed names the same collection with any standard library.
#ifndef CMAPS_COLLECTION_INTERNAL_RANDOM_H_
#define CMAPS_COLLECTION_INTERNAL_RANDOM_H_

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace cmaps::collection_internal {

// splitmix64 of seed ^ stream: independent streams per shape from one seed.
uint64_t MixSeed(uint64_t seed, uint64_t stream);

class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}

  double Uniform();                      // [0, 1), 53 random bits
  double Uniform(double lo, double hi);  // [lo, hi)
  double Normal();                       // standard normal (Box-Muller)
  int UniformInt(int n);                 // [0, n), n >= 1
  Eigen::Vector3d UnitVector();          // uniform on the unit sphere
  Eigen::Matrix3d Rotation();            // uniform on SO(3) (unit quaternion)

 private:
  std::mt19937_64 engine_;
};

}  // namespace cmaps::collection_internal

#endif  // CMAPS_COLLECTION_INTERNAL_RANDOM_H_
