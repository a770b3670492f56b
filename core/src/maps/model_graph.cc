// The model graph M_init (Sec. 2.2): validation of the initial maps and graph queries.
#include "cmaps/maps/model_graph.h"

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"

namespace cmaps {

ModelGraph::ModelGraph(int num_shapes)
    : num_shapes_(num_shapes < 0 ? 0 : num_shapes), out_(num_shapes_), in_(num_shapes_) {}

absl::Status ModelGraph::AddMap(InitialMap map,
                                const std::vector<int>& samples_per_shape) {
  if (static_cast<int>(samples_per_shape.size()) != num_shapes_) {
    return absl::InvalidArgumentError(
        absl::StrCat("samples_per_shape has ", samples_per_shape.size(),
                     " entries for a graph of ", num_shapes_, " shapes"));
  }
  const std::string name = absl::StrCat("initial map ", map.source, " -> ", map.target);
  if (map.source < 0 || map.source >= num_shapes_ || map.target < 0 ||
      map.target >= num_shapes_) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": shape index out of range [0, ", num_shapes_, ")"));
  }
  if (map.source == map.target) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": a shape cannot map to itself"));
  }
  // `!(w > 0)` also rejects NaN.
  if (!(map.weight > 0.0) || map.weight == std::numeric_limits<double>::infinity()) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": weight must be positive and finite, got ", map.weight));
  }
  const int source_size = samples_per_shape[map.source];
  const int target_size = samples_per_shape[map.target];
  if (static_cast<int64_t>(map.map.size()) != source_size) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": map has ", map.map.size(),
                                                   " entries, the source has ",
                                                   source_size, " samples"));
  }
  for (size_t s = 0; s < map.map.size(); ++s) {
    const int t = map.map[s];
    if (t != kUnmapped && (t < 0 || t >= target_size)) {
      return absl::InvalidArgumentError(absl::StrCat(name, ": sample ", s, " maps to ", t,
                                                     ", outside the target's ",
                                                     target_size, " samples"));
    }
  }
  if (Find(map.source, map.target) != nullptr) {
    return absl::AlreadyExistsError(absl::StrCat(name, ": duplicate map"));
  }
  const int index = static_cast<int>(maps_.size());
  out_[map.source].push_back(index);
  in_[map.target].push_back(index);
  maps_.push_back(std::move(map));
  return absl::OkStatus();
}

const InitialMap* ModelGraph::Find(int source, int target) const {
  if (source < 0 || source >= num_shapes_ || target < 0 || target >= num_shapes_) {
    return nullptr;
  }
  // out_maps(source) is short (the valence), so a linear scan is the cheapest lookup.
  for (const int index : out_[source]) {
    if (maps_[index].target == target) return &maps_[index];
  }
  return nullptr;
}

double ModelGraph::AverageValence() const {
  if (num_shapes_ == 0) return 0.0;
  return static_cast<double>(maps_.size()) / num_shapes_;
}

bool ModelGraph::IsConnected() const {
  if (num_shapes_ <= 1) return true;
  std::vector<char> seen(num_shapes_, 0);
  std::vector<int> stack = {0};
  seen[0] = 1;
  int reached = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    auto visit = [&](int j) {
      if (!seen[j]) {
        seen[j] = 1;
        ++reached;
        stack.push_back(j);
      }
    };
    for (const int index : out_[i]) visit(maps_[index].target);
    for (const int index : in_[i]) visit(maps_[index].source);
  }
  return reached == num_shapes_;
}

}  // namespace cmaps
