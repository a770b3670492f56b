#include "cmaps/maps/map_cycle_scores.h"

#include <algorithm>

namespace cmaps {
namespace {

// Mean over the samples of maps[0]'s source of the distance from s to its image
// through every map in turn (the last one returns to the source); -1 when no sample
// makes it round.
double MeanReturnDistance(std::span<const InitialMap* const> maps, const Shape& shape) {
  double total = 0.0;
  int count = 0;
  for (int s = 0; s < static_cast<int>(maps[0]->map.size()); ++s) {
    int x = s;
    for (const InitialMap* map : maps) {
      x = x < static_cast<int>(map->map.size()) ? map->map[x] : kUnmapped;
      if (x == kUnmapped) break;
    }
    if (x == kUnmapped || x >= shape.num_samples()) continue;
    total += shape.distances(s, x);
    ++count;
  }
  return count > 0 ? total / count : -1.0;
}

double Median(std::vector<double>& values) {
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

std::vector<MapCycleScore> MapCycleScores(const ModelGraph& graph,
                                          std::span<const Shape> shapes, int max_cycles) {
  std::vector<MapCycleScore> out(graph.maps().size());
  std::vector<double> returns;
  for (size_t m = 0; m < graph.maps().size(); ++m) {
    const InitialMap& map = graph.maps()[m];
    const int i = map.source, j = map.target;
    const Shape& shape = shapes[i];
    returns.clear();
    const auto add = [&](std::initializer_list<const InitialMap*> cycle) {
      const double r = MeanReturnDistance(std::span(cycle.begin(), cycle.size()), shape);
      if (r >= 0.0) returns.push_back(r);
    };
    if (const InitialMap* back = graph.Find(j, i)) add({&map, back});
    int three = 0;
    for (const int next : graph.out_maps(j)) {
      if (three >= max_cycles) break;
      const InitialMap& jk = graph.maps()[next];
      if (jk.target == i) continue;
      if (const InitialMap* ki = graph.Find(jk.target, i)) {
        add({&map, &jk, ki});
        ++three;
      }
    }
    out[m].cycles = static_cast<int>(returns.size());
    if (!returns.empty()) out[m].score = Median(returns);
  }
  return out;
}

}  // namespace cmaps
