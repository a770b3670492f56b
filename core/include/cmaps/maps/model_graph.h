// The model graph M_init (Sec. 2.2): shapes as nodes, weighted directed initial maps
// X_ij^init between their samples as edges. Sparse: only the given pairs are stored.
#ifndef CMAPS_MAPS_MODEL_GRAPH_H_
#define CMAPS_MAPS_MODEL_GRAPH_H_

#include <vector>

#include "absl/status/status.h"
#include "cmaps/maps/point_map.h"

namespace cmaps {

struct InitialMap {
  int source = 0;       // shape index
  int target = 0;       // shape index
  double weight = 1.0;  // w_ij^init > 0
  PointMap map;         // size M_source; kUnmapped where the input gave no image
};

class ModelGraph {
 public:
  explicit ModelGraph(int num_shapes = 0);

  // Fails on an out-of-range shape, a self map, a duplicate (source, target), a
  // non-positive weight or a map whose size or images do not fit the sample counts.
  absl::Status AddMap(InitialMap map, const std::vector<int>& samples_per_shape);

  int num_shapes() const { return num_shapes_; }
  const std::vector<InitialMap>& maps() const { return maps_; }
  // Indices into maps() of the maps leaving / entering shape i.
  const std::vector<int>& out_maps(int i) const { return out_[i]; }
  const std::vector<int>& in_maps(int i) const { return in_[i]; }
  // nullptr when there is no map i -> j.
  const InitialMap* Find(int source, int target) const;
  // G of the paper (Sec. 3.1): the mean number of maps entering a shape.
  double AverageValence() const;
  // True when every shape is reachable from every other ignoring directions.
  bool IsConnected() const;

 private:
  int num_shapes_;
  std::vector<InitialMap> maps_;
  std::vector<std::vector<int>> out_, in_;
};

}  // namespace cmaps

#endif  // CMAPS_MAPS_MODEL_GRAPH_H_
