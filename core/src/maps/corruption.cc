// Ground-truth initial maps with seeded corruption (rules in corruption.h).
#include "cmaps/maps/corruption.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <span>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

// Vertex adjacency of a triangle mesh in compressed rows (neighbours of v are
// ids[offsets[v] .. offsets[v + 1])). Faces with an out-of-range id are ignored.
struct VertexAdjacency {
  std::vector<int> offsets;
  std::vector<int> ids;
};

VertexAdjacency BuildAdjacency(const TriangleMesh& mesh) {
  const int n = mesh.num_vertices();
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<size_t>(mesh.num_faces()) * 6);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.faces(f, c);
      const int b = mesh.faces(f, (c + 1) % 3);
      if (a < 0 || a >= n || b < 0 || b >= n || a == b) continue;
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  VertexAdjacency adjacency;
  adjacency.offsets.assign(n + 1, 0);
  adjacency.ids.reserve(edges.size());
  for (const auto& [a, b] : edges) {
    ++adjacency.offsets[a + 1];
    adjacency.ids.push_back(b);
  }
  for (int v = 0; v < n; ++v) adjacency.offsets[v + 1] += adjacency.offsets[v];
  return adjacency;
}

// The vertices within `rings` edge steps of `center`, `center` excluded. `stamp` is a
// #V scratch array; `stamp_value` must be unique per call.
void KRing(const VertexAdjacency& adjacency, int center, int rings,
           std::vector<int>& stamp, int stamp_value, std::vector<int>& ball) {
  ball.clear();
  stamp[center] = stamp_value;
  size_t frontier_begin = 0;
  ball.push_back(center);
  for (int ring = 0; ring < rings; ++ring) {
    const size_t frontier_end = ball.size();
    for (size_t k = frontier_begin; k < frontier_end; ++k) {
      const int v = ball[k];
      for (int e = adjacency.offsets[v]; e < adjacency.offsets[v + 1]; ++e) {
        const int u = adjacency.ids[e];
        if (stamp[u] != stamp_value) {
          stamp[u] = stamp_value;
          ball.push_back(u);
        }
      }
    }
    frontier_begin = frontier_end;
  }
  ball.erase(ball.begin());  // the center
}

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

int64_t RoundCount(double fraction, int64_t total) {
  return std::clamp<int64_t>(std::llround(fraction * static_cast<double>(total)), 0,
                             total);
}

absl::Status CheckTemplate(const std::vector<int>& vertices, size_t expected_size,
                           int num_vertices, int shape, const char* what) {
  if (vertices.size() != expected_size) {
    return absl::InvalidArgumentError(absl::StrCat("shape ", shape, ": ", what, " has ",
                                                   vertices.size(), " points, expected ",
                                                   expected_size));
  }
  for (size_t k = 0; k < vertices.size(); ++k) {
    if (vertices[k] < 0 || vertices[k] >= num_vertices) {
      return absl::InvalidArgumentError(
          absl::StrCat("shape ", shape, ": ", what, " point ", k, " is vertex ",
                       vertices[k], ", outside [0, ", num_vertices, ")"));
    }
  }
  return absl::OkStatus();
}

// Checks the sizes and ranges MakeCorruptedMaps promises to refuse; returns the template
// size K (the rows of every map).
absl::StatusOr<size_t> CheckInputs(std::span<const TriangleMesh> meshes,
                                   std::span<const ShapeGroundTruth> truth,
                                   std::span<const std::pair<int, int>> pairs) {
  const int n = static_cast<int>(meshes.size());
  if (truth.size() != meshes.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(meshes.size(), " meshes but ", truth.size(), " ground truths"));
  }
  if (n == 0) return absl::InvalidArgumentError("no shapes");
  const size_t template_size = truth[0].template_to_vertex.size();
  if (template_size == 0) return absl::InvalidArgumentError("empty ground truth");
  for (int i = 0; i < n; ++i) {
    CMAPS_RETURN_IF_ERROR(CheckTemplate(truth[i].template_to_vertex, template_size,
                                        meshes[i].num_vertices(), i, "ground truth"));
    if (truth[i].template_to_vertex_mirrored.has_value()) {
      CMAPS_RETURN_IF_ERROR(CheckTemplate(*truth[i].template_to_vertex_mirrored,
                                          template_size, meshes[i].num_vertices(), i,
                                          "mirrored ground truth"));
    }
  }
  for (const auto& [source, target] : pairs) {
    if (source < 0 || source >= n || target < 0 || target >= n || source == target) {
      return absl::InvalidArgumentError(
          absl::StrCat("bad pair (", source, ", ", target, ") for ", n, " shapes"));
    }
  }
  return template_size;
}

// Which maps are flipped: exactly round(flip_fraction * #pairs), from a generator of
// their own so that the rows' draws do not depend on it. Fails when a flipped map's
// target has no mirrored ground truth.
absl::StatusOr<std::vector<char>> ChooseFlippedMaps(
    std::span<const ShapeGroundTruth> truth, std::span<const std::pair<int, int>> pairs,
    const CorruptionOptions& options) {
  const int num_pairs = static_cast<int>(pairs.size());
  std::vector<char> flipped(num_pairs, 0);
  std::mt19937_64 rng(SplitMix64(options.seed ^ 0x666C6970ULL));  // "flip"
  std::vector<int> order(num_pairs);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  const int64_t count = RoundCount(options.flip_fraction, num_pairs);
  for (int64_t k = 0; k < count; ++k) flipped[order[k]] = 1;
  for (int p = 0; p < num_pairs; ++p) {
    const int target = pairs[p].second;
    if (flipped[p] && !truth[target].template_to_vertex_mirrored.has_value()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "flip_fraction > 0 but shape ", target, " has no mirrored ground truth"));
    }
  }
  return flipped;
}

// Closed k-rings (KRing with its center) on the collection's meshes, with each mesh's
// adjacency built on first use.
class MeshBalls {
 public:
  explicit MeshBalls(std::span<const TriangleMesh> meshes)
      : meshes_(meshes), adjacency_(meshes.size()), stamps_(meshes.size()) {}

  // Every vertex of `shape` within `rings` edge steps of `center`, `center` last.
  void ClosedBall(int shape, int center, int rings, std::vector<int>& out) {
    if (!adjacency_[shape].has_value()) {
      adjacency_[shape] = BuildAdjacency(meshes_[shape]);
      stamps_[shape].assign(meshes_[shape].num_vertices(), -1);
    }
    KRing(*adjacency_[shape], center, rings, stamps_[shape], ++stamp_value_, out);
    out.push_back(center);
  }

 private:
  std::span<const TriangleMesh> meshes_;
  std::vector<std::optional<VertexAdjacency>> adjacency_;
  std::vector<std::vector<int>> stamps_;
  int stamp_value_ = 0;
};

// The rows of every source vertex (template points k with gt_S[k] = v), in the
// compressed rows of VertexAdjacency (offsets / ids read as vertex -> rows).
VertexAdjacency RowsOfVertex(const std::vector<int>& source_vertices, int num_vertices) {
  VertexAdjacency index;
  index.offsets.assign(num_vertices + 1, 0);
  for (const int v : source_vertices) ++index.offsets[v + 1];
  for (int v = 0; v < num_vertices; ++v) index.offsets[v + 1] += index.offsets[v];
  index.ids.resize(source_vertices.size());
  std::vector<int> fill(index.offsets.begin(), index.offsets.end() - 1);
  for (size_t r = 0; r < source_vertices.size(); ++r) {
    index.ids[fill[source_vertices[r]]++] = static_cast<int>(r);
  }
  return index;
}

// The per-map state of the corruption: the shuffled row order every kind draws from
// and which rows are already wrong (jitter skips them).
struct RowDraw {
  std::mt19937_64& rng;
  const std::vector<int64_t>& order;
  std::vector<char>& is_wrong;
};

// wrong_patch_rings = 0: the first `wrong_count` rows of the order each get a target
// drawn uniformly among the target vertices other than the correct one.
int64_t ScatterWrongRows(int num_target_vertices, int64_t wrong_count, RowDraw draw,
                         VertexMap& map) {
  std::uniform_int_distribution<int> other(0, num_target_vertices - 2);
  for (int64_t k = 0; k < wrong_count; ++k) {
    int& t = map.target_vertices[draw.order[k]];
    const int value = other(draw.rng);  // uniform over the vertices other than t
    t = value >= t ? value + 1 : value;
    draw.is_wrong[draw.order[k]] = 1;
  }
  return wrong_count;
}

// wrong_patch_rings = R > 0: seeds in the shuffled row order; each grows a patch of
// radius R on the source and sends it onto the ball of radius R around one random
// target vertex, until `wrong_count` rows are wrong (the last patch is cut). Returns
// the wrong rows and adds the patches to `*patches`.
int64_t PatchWrongRows(const VertexAdjacency& rows_of_vertex, int num_target_vertices,
                       int64_t wrong_count, int rings, MeshBalls& balls, RowDraw draw,
                       VertexMap& map, int64_t* patches) {
  const int64_t rows = static_cast<int64_t>(map.source_vertices.size());
  std::uniform_int_distribution<int> any_target(0, num_target_vertices - 1);
  std::vector<int> ball, target_ball;
  int64_t wrong = 0;
  for (int64_t k = 0; k < rows && wrong < wrong_count; ++k) {
    if (draw.is_wrong[draw.order[k]]) continue;
    balls.ClosedBall(map.source, map.source_vertices[draw.order[k]], rings, ball);
    balls.ClosedBall(map.target, any_target(draw.rng), rings, target_ball);
    std::uniform_int_distribution<size_t> pick(0, target_ball.size() - 1);
    ++*patches;
    for (const int v : ball) {
      for (int e = rows_of_vertex.offsets[v];
           e < rows_of_vertex.offsets[v + 1] && wrong < wrong_count; ++e) {
        const int r = rows_of_vertex.ids[e];
        if (draw.is_wrong[r]) continue;
        draw.is_wrong[r] = 1;
        map.target_vertices[r] = target_ball[pick(draw.rng)];
        ++wrong;
      }
    }
  }
  return wrong;
}

// The first `jitter_count` rows of the order that are not wrong each move to a vertex
// within `rings` steps of their target (itself excluded); returns the rows that moved.
int64_t JitterRows(int64_t jitter_count, int rings, MeshBalls& balls, RowDraw draw,
                   VertexMap& map) {
  const int64_t rows = static_cast<int64_t>(map.target_vertices.size());
  std::vector<int> ball;
  int64_t jittered = 0, moved = 0;
  for (int64_t k = 0; k < rows && jittered < jitter_count; ++k) {
    if (draw.is_wrong[draw.order[k]]) continue;
    ++jittered;
    int& t = map.target_vertices[draw.order[k]];
    balls.ClosedBall(map.target, t, rings, ball);
    ball.pop_back();  // t itself
    if (ball.empty()) continue;
    std::uniform_int_distribution<size_t> pick(0, ball.size() - 1);
    t = ball[pick(draw.rng)];
    ++moved;
  }
  return moved;
}

}  // namespace

absl::Status CorruptionOptions::Validate() const {
  auto in_unit = [](double x) { return x >= 0.0 && x <= 1.0; };  // false for NaN
  if (!in_unit(wrong_fraction)) {
    return absl::InvalidArgumentError(
        absl::StrCat("wrong_fraction must be in [0, 1], got ", wrong_fraction));
  }
  if (!in_unit(jitter_fraction) || wrong_fraction + jitter_fraction > 1.0 + 1e-12) {
    return absl::InvalidArgumentError(absl::StrCat(
        "jitter_fraction must be in [0, 1 - wrong_fraction], got ", jitter_fraction));
  }
  if (jitter_rings < 1 || jitter_rings > 64) {
    return absl::InvalidArgumentError(
        absl::StrCat("jitter_rings must be in [1, 64], got ", jitter_rings));
  }
  if (wrong_patch_rings < 0 || wrong_patch_rings > 64) {
    return absl::InvalidArgumentError(
        absl::StrCat("wrong_patch_rings must be in [0, 64], got ", wrong_patch_rings));
  }
  if (!in_unit(flip_fraction)) {
    return absl::InvalidArgumentError(
        absl::StrCat("flip_fraction must be in [0, 1], got ", flip_fraction));
  }
  if (!(weight > 0.0) || !std::isfinite(weight)) {
    return absl::InvalidArgumentError(
        absl::StrCat("weight must be positive and finite, got ", weight));
  }
  return absl::OkStatus();
}

std::string CorruptionSummary::BriefReport() const {
  return absl::StrFormat(
      "%d maps (%d flipped), %d rows: %d wrong (%d patches), %d jittered", maps,
      flipped_maps, rows, wrong_rows, wrong_patches, jittered_rows);
}

absl::StatusOr<std::vector<VertexMap>> MakeCorruptedMaps(
    std::span<const TriangleMesh> meshes, std::span<const ShapeGroundTruth> truth,
    std::span<const std::pair<int, int>> pairs, const CorruptionOptions& options,
    CorruptionSummary* summary) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  CMAPS_ASSIGN_OR_RETURN(const size_t template_size, CheckInputs(meshes, truth, pairs));
  CMAPS_ASSIGN_OR_RETURN(const std::vector<char> flipped,
                         ChooseFlippedMaps(truth, pairs, options));

  const int64_t rows = static_cast<int64_t>(template_size);
  const int64_t wrong_count = RoundCount(options.wrong_fraction, rows);
  const int64_t jitter_count =
      std::min(RoundCount(options.jitter_fraction, rows), rows - wrong_count);
  MeshBalls balls(meshes);
  std::vector<std::optional<VertexAdjacency>> rows_of_vertex(meshes.size());
  std::vector<int64_t> order(rows);
  std::vector<char> is_wrong(rows);

  CorruptionSummary local;
  std::vector<VertexMap> maps;
  maps.reserve(pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    const auto [source, target] = pairs[p];
    const int num_target_vertices = meshes[target].num_vertices();
    // Every map has its own generator, seeded from (seed, source, target).
    std::mt19937_64 rng(
        SplitMix64(options.seed ^ SplitMix64((static_cast<uint64_t>(source) << 32) |
                                             static_cast<uint32_t>(target))));
    VertexMap map;
    map.source = source;
    map.target = target;
    map.weight = options.weight;
    map.source_vertices = truth[source].template_to_vertex;
    map.target_vertices = flipped[p] ? *truth[target].template_to_vertex_mirrored
                                     : truth[target].template_to_vertex;

    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::fill(is_wrong.begin(), is_wrong.end(), 0);
    const RowDraw draw{rng, order, is_wrong};
    if (num_target_vertices > 1 && options.wrong_patch_rings == 0) {
      local.wrong_rows += ScatterWrongRows(num_target_vertices, wrong_count, draw, map);
    } else if (num_target_vertices > 1 && wrong_count > 0) {
      if (!rows_of_vertex[source].has_value()) {
        rows_of_vertex[source] =
            RowsOfVertex(map.source_vertices, meshes[source].num_vertices());
      }
      local.wrong_rows += PatchWrongRows(*rows_of_vertex[source], num_target_vertices,
                                         wrong_count, options.wrong_patch_rings, balls,
                                         draw, map, &local.wrong_patches);
    }
    if (jitter_count > 0) {
      local.jittered_rows +=
          JitterRows(jitter_count, options.jitter_rings, balls, draw, map);
    }
    local.rows += rows;
    ++local.maps;
    if (flipped[p]) ++local.flipped_maps;
    maps.push_back(std::move(map));
  }
  if (summary != nullptr) *summary = local;
  return maps;
}

}  // namespace cmaps
