// Ground-truth initial maps with seeded corruption (rules in corruption.h).
#include "cmaps/maps/corruption.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>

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

  // Which maps are flipped: an exact count, from a generator of its own.
  const int num_pairs = static_cast<int>(pairs.size());
  std::vector<char> flipped(num_pairs, 0);
  {
    std::mt19937_64 rng(SplitMix64(options.seed ^ 0x666C6970ULL));  // "flip"
    std::vector<int> order(num_pairs);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    const int64_t count = RoundCount(options.flip_fraction, num_pairs);
    for (int64_t k = 0; k < count; ++k) flipped[order[k]] = 1;
  }
  for (int p = 0; p < num_pairs; ++p) {
    const int target = pairs[p].second;
    if (flipped[p] && !truth[target].template_to_vertex_mirrored.has_value()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "flip_fraction > 0 but shape ", target, " has no mirrored ground truth"));
    }
  }

  const int64_t rows = static_cast<int64_t>(template_size);
  const int64_t wrong_count = RoundCount(options.wrong_fraction, rows);
  const int64_t jitter_count =
      std::min(RoundCount(options.jitter_fraction, rows), rows - wrong_count);
  std::vector<std::optional<VertexAdjacency>> adjacency(n);
  std::vector<std::vector<int>> stamps(n);
  int stamp_value = 0;
  auto ensure_adjacency = [&](int shape) {
    if (!adjacency[shape].has_value()) {
      adjacency[shape] = BuildAdjacency(meshes[shape]);
      stamps[shape].assign(meshes[shape].num_vertices(), -1);
    }
  };
  // The balls of KRing with their center: every vertex within `rings` steps.
  auto closed_ball = [&](int shape, int center, int rings, std::vector<int>& out) {
    ensure_adjacency(shape);
    KRing(*adjacency[shape], center, rings, stamps[shape], ++stamp_value, out);
    out.push_back(center);
  };
  // Rows of every source vertex (template points k with gt_S[k] = v), for patches.
  std::vector<std::optional<VertexAdjacency>> rows_of_vertex(n);
  std::vector<int> ball, target_ball;
  std::vector<int64_t> order(rows);
  std::vector<char> is_wrong(rows);

  CorruptionSummary local;
  std::vector<VertexMap> maps;
  maps.reserve(pairs.size());
  for (int p = 0; p < num_pairs; ++p) {
    const auto [source, target] = pairs[p];
    const std::vector<int>& target_truth =
        flipped[p] ? *truth[target].template_to_vertex_mirrored
                   : truth[target].template_to_vertex;
    const int num_target_vertices = meshes[target].num_vertices();
    std::mt19937_64 rng(
        SplitMix64(options.seed ^ SplitMix64((static_cast<uint64_t>(source) << 32) |
                                             static_cast<uint32_t>(target))));
    VertexMap map;
    map.source = source;
    map.target = target;
    map.weight = options.weight;
    map.source_vertices = truth[source].template_to_vertex;
    map.target_vertices = target_truth;

    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::fill(is_wrong.begin(), is_wrong.end(), 0);
    if (num_target_vertices > 1 && options.wrong_patch_rings == 0) {
      std::uniform_int_distribution<int> other(0, num_target_vertices - 2);
      for (int64_t k = 0; k < wrong_count; ++k) {
        int& t = map.target_vertices[order[k]];
        const int draw = other(rng);  // uniform over the vertices other than t
        t = draw >= t ? draw + 1 : draw;
        is_wrong[order[k]] = 1;
        ++local.wrong_rows;
      }
    } else if (num_target_vertices > 1 && wrong_count > 0) {
      if (!rows_of_vertex[source].has_value()) {
        VertexAdjacency index;  // offsets / ids reused as vertex -> rows
        const int nv = meshes[source].num_vertices();
        index.offsets.assign(nv + 1, 0);
        for (const int v : map.source_vertices) ++index.offsets[v + 1];
        for (int v = 0; v < nv; ++v) index.offsets[v + 1] += index.offsets[v];
        index.ids.resize(map.source_vertices.size());
        std::vector<int> fill(index.offsets.begin(), index.offsets.end() - 1);
        for (int64_t r = 0; r < rows; ++r) {
          index.ids[fill[map.source_vertices[r]]++] = static_cast<int>(r);
        }
        rows_of_vertex[source] = std::move(index);
      }
      const VertexAdjacency& index = *rows_of_vertex[source];
      std::uniform_int_distribution<int> any_target(0, num_target_vertices - 1);
      int64_t wrong = 0;
      // Seeds in the shuffled row order; each grows a patch on the source and sends it
      // onto the ball around one random target vertex.
      for (int64_t k = 0; k < rows && wrong < wrong_count; ++k) {
        if (is_wrong[order[k]]) continue;
        closed_ball(source, map.source_vertices[order[k]], options.wrong_patch_rings,
                    ball);
        closed_ball(target, any_target(rng), options.wrong_patch_rings, target_ball);
        std::uniform_int_distribution<size_t> pick(0, target_ball.size() - 1);
        ++local.wrong_patches;
        for (const int v : ball) {
          for (int e = index.offsets[v]; e < index.offsets[v + 1] && wrong < wrong_count;
               ++e) {
            const int r = index.ids[e];
            if (is_wrong[r]) continue;
            is_wrong[r] = 1;
            map.target_vertices[r] = target_ball[pick(rng)];
            ++wrong;
          }
        }
      }
      local.wrong_rows += wrong;
    }
    if (jitter_count > 0) {
      int64_t jittered = 0;
      for (int64_t k = 0; k < rows && jittered < jitter_count; ++k) {
        if (is_wrong[order[k]]) continue;
        ++jittered;
        int& t = map.target_vertices[order[k]];
        closed_ball(target, t, options.jitter_rings, ball);
        ball.pop_back();  // t itself
        if (ball.empty()) continue;
        std::uniform_int_distribution<size_t> pick(0, ball.size() - 1);
        t = ball[pick(rng)];
        ++local.jittered_rows;
      }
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
