// Validation and light cleaning of a triangle mesh before any heavy work (sampling,
// geodesics), and the report that says what the input looked like. The policy, also in
// docs/INPUT.md:
//
// Fatal (InvalidArgument naming the mesh): no vertices, no faces, a non-finite (NaN or
// Inf) coordinate, a face index outside [0, #V), no face left after removing degenerate
// ones, a zero or non-finite total area.
//
// Repaired, counted in MeshReport:
//  - degenerate faces (a repeated vertex index, or an area <= kDegenerateRelativeArea
//    times the squared longest edge: numerically zero) are removed; they carry no area
//    and break cotangent weights and geodesic front propagation;
//  - duplicate faces (the same three vertices as an earlier face, in any order or
//    orientation) are removed; they would count area twice and fake non-manifold edges.
//
// Accepted as they are, counted (a triangle soup is fine for cmaps: it samples points
// and measures distances, it never walks halfedges):
//  - non-manifold edges (more than two faces) and vertices (faces around the vertex form
//    more than one fan, e.g. a bow-tie). Vertices are never duplicated: every vertex id
//    stays the input file's id;
//  - unreferenced vertices: kept so ids stay the file's; they belong to no component
//    (ConnectedComponents gives -1) and are never sampled;
//  - several connected components: kept; later stages sample the main one (component 0
//    of ConnectedComponents, the largest by area).
// Surviving faces keep their order and orientation; only removed faces disappear.
#ifndef CMAPS_MESH_MESH_VALIDATION_H_
#define CMAPS_MESH_MESH_VALIDATION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps {

// A face whose area is at most this times its squared longest edge is degenerate. The
// computed area of an exactly flat triangle is rounding noise, about 1e-16 times the
// squared edge, so 1e-12 catches flat and needle faces (height < 2e-12 edge) and keeps
// every real sliver.
inline constexpr double kDegenerateRelativeArea = 1e-12;

// What a mesh looked like when it was loaded and what cleaning did. Counts refer to the
// mesh after cleaning unless they say "removed".
struct MeshReport {
  std::string name;    // the mesh name (file stem)
  std::string format;  // e.g. "ply binary_little_endian"; set by LoadMesh only

  int num_vertices = 0;  // #V, the file's vertices, all kept (ids unchanged)
  int num_faces = 0;     // #F, triangles kept after cleaning

  // Set by LoadMesh (0 for a mesh validated in memory).
  int64_t input_faces = 0;            // faces (polygons) as the file lists them
  int64_t polygons_triangulated = 0;  // faces with more than 3 vertices, fan-split
  int64_t stl_corners_merged = 0;     // STL only: corners merged into shared vertices

  int degenerate_faces_removed = 0;  // repeated index or numerically zero area
  int duplicate_faces_removed = 0;   // same vertex set as an earlier face

  int unreferenced_vertices = 0;          // in no face; kept, never sampled
  int boundary_edges = 0;                 // edges with exactly one face
  int non_manifold_edges = 0;             // edges with three or more faces
  int non_manifold_vertices = 0;          // faces around the vertex form > 1 fan
  int inconsistently_oriented_edges = 0;  // two faces traverse the edge the same way

  int num_components = 0;                     // connected through shared vertices
  double surface_area = 0.0;                  // in squared file units
  double main_component_area_fraction = 0.0;  // area of component 0 / surface_area

  bool is_manifold() const {
    return non_manifold_edges == 0 && non_manifold_vertices == 0;
  }

  // One line, e.g. "tr_reg_000: 6890 vertices, 13776 faces, 1 component (main 100.0% of
  // area), 0 boundary edges, manifold; removed 0 degenerate + 0 duplicate faces; 0
  // unreferenced vertices" ("non-manifold (E edges, V vertices)" otherwise).
  std::string BriefReport() const;
  // Every field, one per line.
  std::string FullReport() const;
};

// Checks and cleans `mesh` as the file comment says. Returns the cleaned mesh (same
// vertices, surviving faces) and fills `report` (may be null). Errors are
// InvalidArgument and start with "<mesh.name>: ".
absl::StatusOr<TriangleMesh> ValidateAndClean(TriangleMesh mesh, MeshReport* report);

// Component id per vertex (#V entries): components are sets of faces connected through
// shared vertices, numbered by decreasing total area (ties: by smallest vertex id), so
// component 0 is the main one. Unreferenced vertices get -1. Faces with an index out of
// range are ignored.
std::vector<int> ConnectedComponents(const TriangleMesh& mesh);

// Total face area of each component, indexed by the ids of ConnectedComponents(mesh)
// (pass its result as `component`). In squared file units, decreasing.
std::vector<double> ComponentAreas(const TriangleMesh& mesh,
                                   const std::vector<int>& component);

}  // namespace cmaps

#endif  // CMAPS_MESH_MESH_VALIDATION_H_
