// How far each initial map disagrees with the short cycles through it.
//
// A flipped map (a symmetric body's left-right flip, or the matcher's swap of left and
// right limbs) is as isometric as the right one, so no weight of the map alone sees it.
// The cycles through it do: composed with right maps around a 2-cycle i -> j -> i or a
// 3-cycle i -> j -> k -> i, it sends the samples of i far from themselves. The score of
// a map is the median, over the 2- and 3-cycles of the model graph that contain it, of
// each cycle's mean return distance (mean over the samples s of i of d_i(s, c(s)), c
// the composed maps, unmapped samples skipped), in the normalised units of
// Shape::distances. A right map's cycles return near their start unless another map of
// the cycle is wrong; the median is that of the typical cycle through the map, so a
// few wrong neighbours do not move it.
#ifndef CMAPS_MAPS_MAP_CYCLE_SCORES_H_
#define CMAPS_MAPS_MAP_CYCLE_SCORES_H_

#include <span>
#include <vector>

#include "cmaps/maps/model_graph.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct MapCycleScore {
  double score = 0.0;  // median mean return distance; 0 without cycles
  int cycles = 0;      // 2- and 3-cycles through the map (capped, see below)
};

// One entry per graph.maps() entry. At most `max_cycles` 3-cycles per map are used
// (the first ones found, in shape order), so the cost is O(maps x max_cycles x M).
std::vector<MapCycleScore> MapCycleScores(const ModelGraph& graph,
                                          std::span<const Shape> shapes,
                                          int max_cycles = 64);

}  // namespace cmaps

#endif  // CMAPS_MAPS_MAP_CYCLE_SCORES_H_
