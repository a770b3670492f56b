// The shapes the CSV fuzz targets read against, and their seeds are written for: three
// shapes "a", "b", "c" of 8 vertices (a cube's corners), 4 samples each, every vertex
// mapped to a sample. Built in code, so a fuzz target needs no file.
#ifndef CMAPS_FUZZ_FUZZ_SHAPES_H_
#define CMAPS_FUZZ_FUZZ_SHAPES_H_

#include <string>
#include <vector>

#include "cmaps/shape/shape.h"

namespace cmaps::fuzz {

const std::vector<Shape>& FuzzShapes();

// An initial-map CSV over FuzzShapes(): every ordered pair, each vertex to a vertex of
// the target, with or without the weight column.
std::string FuzzInitialMapsCsv(bool with_weight);

}  // namespace cmaps::fuzz

#endif  // CMAPS_FUZZ_FUZZ_SHAPES_H_
