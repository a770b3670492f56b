// A mesh seen by a person: an orthographic view along the mesh's least principal axis,
// its largest axis upright, flat-shaded triangles in back-to-front order (the
// painter's algorithm), fitted into a box of the picture. Principal axes rather than
// the file's axes because collections come in any orientation (the default collection
// rotates every shape at random); axis signs follow the third moments, so similar
// shapes face the same way (upright figures: head up, belly to the viewer).
#ifndef CMAPS_CLIENT_TRANSFER_MESH_VIEW_H_
#define CMAPS_CLIENT_TRANSFER_MESH_VIEW_H_

#include <vector>

#include "cmaps/mesh/triangle_mesh.h"
#include "transfer/attribute_colors.h"

namespace cmaps::cli {

struct Box {
  double x = 0, y = 0, width = 0, height = 0;  // pixels, y downwards
};

struct ScreenTriangle {
  double x[3], y[3];  // pixels, y downwards
  Rgb color;          // the mean of its vertices' colours, shaded
};

// The triangles of `mesh` in drawing order (farthest first), `colors` per vertex.
std::vector<ScreenTriangle> ViewMesh(const TriangleMesh& mesh,
                                     const std::vector<Rgb>& colors, const Box& box);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_TRANSFER_MESH_VIEW_H_
