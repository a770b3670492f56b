// Point maps as 0/1 soft maps (Sec. 2.1).
#include "cmaps/maps/point_map.h"

#include <vector>

namespace cmaps {

SoftMap ToSoftMap(const PointMap& map, int target_size) {
  const int rows = static_cast<int>(map.size());
  SoftMap x(rows, target_size < 0 ? 0 : target_size);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(map.size());
  for (int s = 0; s < rows; ++s) {
    const int t = map[s];
    // An image outside [0, target_size) is treated as unmapped: ToSoftMap never writes
    // outside the matrix, whatever the caller passes.
    if (t >= 0 && t < target_size) entries.emplace_back(s, t, 1.0);
  }
  x.setFromTriplets(entries.begin(), entries.end());
  x.makeCompressed();
  return x;
}

}  // namespace cmaps
