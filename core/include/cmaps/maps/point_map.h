// Point-to-point maps and soft maps between the samples of two shapes.
//
// Convention (docs/DESIGN-NOTES.md): a map from S to T is stored with ROWS indexed by
// the samples of S. Row s of a soft map is a distribution over the samples of T (the
// paper calls it a column), so the composition S1 -> Sj -> Si is C_1j * X_ji.
#ifndef CMAPS_MAPS_POINT_MAP_H_
#define CMAPS_MAPS_POINT_MAP_H_

#include <Eigen/SparseCore>
#include <vector>

namespace cmaps {

// image[s] is the sample of T that sample s of S maps to, or kUnmapped.
using PointMap = std::vector<int>;
inline constexpr int kUnmapped = -1;

// M_S by M_T, row-major, rows summing to 1 (or 0 for an unmapped row).
using SoftMap = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// The 0/1 matrix X of a point map (Sec. 2.1); unmapped rows are empty.
SoftMap ToSoftMap(const PointMap& map, int target_size);

}  // namespace cmaps

#endif  // CMAPS_MAPS_POINT_MAP_H_
