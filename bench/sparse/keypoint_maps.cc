#include "sparse/keypoint_maps.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/eval/map_evaluation.h"
#include "cmaps/maps/pair_selection.h"
#include "cmaps/shape/farthest_point_sampling.h"
#include "cmaps/shape/geodesic_distance.h"

namespace cmaps::bench {
namespace {

// K distance fields from the keypoints of one shape, and its Voronoi cells.
absl::Status AddShapeKeypoints(const TriangleMesh& mesh, std::vector<int> keypoints,
                               KeypointCollection& out) {
  CMAPS_ASSIGN_OR_RETURN(GeodesicDistance geodesic, GeodesicDistance::Create(mesh));
  const int num_vertices = mesh.num_vertices();
  const int k_count = static_cast<int>(keypoints.size());
  Eigen::MatrixXf fields(k_count, num_vertices);
  Eigen::VectorXd field;
  for (int k = 0; k < k_count; ++k) {
    geodesic.DistancesFrom(std::span<const int>(&keypoints[k], 1), &field);
    fields.row(k) = field.cast<float>().transpose();
  }
  std::vector<int> nearest(num_vertices, 0);
  for (int v = 0; v < num_vertices; ++v) {
    Eigen::Index best = 0;
    fields.col(v).minCoeff(&best);
    nearest[v] = static_cast<int>(best);
  }
  out.keypoints.push_back(std::move(keypoints));
  out.nearest_keypoint.push_back(std::move(nearest));
  out.keypoint_distances.push_back(std::move(fields));
  return absl::OkStatus();
}

std::mt19937_64 MapRng(uint64_t seed, int source, int target) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                    static_cast<uint32_t>(source), static_cast<uint32_t>(target)};
  return std::mt19937_64(seq);
}

}  // namespace

absl::StatusOr<KeypointCollection> MakeKeypointCollection(
    std::span<const TriangleMesh> meshes, std::span<const ShapeGroundTruth> truth,
    int num_keypoints) {
  if (meshes.size() != truth.size() || meshes.size() < 2) {
    return absl::InvalidArgumentError("need >= 2 shapes, each with its ground truth");
  }
  const int template_size = truth[0].num_template_points();
  if (num_keypoints < 2 || num_keypoints > template_size) {
    return absl::InvalidArgumentError(
        absl::StrCat("keypoints must be in [2, ", template_size, "]"));
  }
  for (size_t i = 0; i < meshes.size(); ++i) {
    if (truth[i].num_template_points() != template_size) {
      return absl::InvalidArgumentError("templates of different sizes");
    }
    for (const int v : truth[i].template_to_vertex) {
      if (v < 0 || v >= meshes[i].num_vertices()) {
        return absl::InvalidArgumentError(
            absl::StrCat("ground truth of shape ", i, " outside its mesh"));
      }
    }
  }
  // Farthest-point sampling over the template vertices of the first shape.
  CMAPS_ASSIGN_OR_RETURN(GeodesicDistance geodesic, GeodesicDistance::Create(meshes[0]));
  FarthestPointSamplingOptions fps;
  fps.num_samples = num_keypoints;
  CMAPS_ASSIGN_OR_RETURN(
      FarthestPointSamples samples,
      GeodesicFarthestPointSampling(geodesic, truth[0].template_to_vertex, fps));
  if (static_cast<int>(samples.samples.size()) != num_keypoints) {
    return absl::InvalidArgumentError("fewer distinct template vertices than keypoints");
  }
  KeypointCollection out;
  out.num_keypoints = num_keypoints;
  for (const int v : samples.samples) {
    const auto& gt = truth[0].template_to_vertex;
    out.template_points.push_back(
        static_cast<int>(std::find(gt.begin(), gt.end(), v) - gt.begin()));
  }
  for (size_t i = 0; i < meshes.size(); ++i) {
    std::vector<int> keypoints;
    for (const int t : out.template_points) {
      keypoints.push_back(truth[i].template_to_vertex[t]);
    }
    CMAPS_RETURN_IF_ERROR(AddShapeKeypoints(meshes[i], std::move(keypoints), out));
    std::vector<int> mirrored;
    if (truth[i].template_to_vertex_mirrored) {
      for (const int t : out.template_points) {
        const int v = (*truth[i].template_to_vertex_mirrored)[t];
        if (v < 0 || v >= meshes[i].num_vertices()) {
          return absl::InvalidArgumentError("mirrored ground truth outside its mesh");
        }
        mirrored.push_back(out.nearest_keypoint[i][v]);
      }
    }
    out.mirrored.push_back(std::move(mirrored));
  }
  return out;
}

absl::Status KeypointMapsOptions::Validate() const {
  if (!(random_fraction >= 0.0 && random_fraction <= 1.0)) {
    return absl::InvalidArgumentError("random_fraction must be in [0, 1]");
  }
  if (!(flip_fraction >= 0.0 && flip_fraction <= 1.0)) {
    return absl::InvalidArgumentError("flip_fraction must be in [0, 1]");
  }
  if (degree < 0) return absl::InvalidArgumentError("degree must be >= 0");
  return absl::OkStatus();
}

std::string KeypointMapsSummary::BriefReport() const {
  return absl::StrFormat("%d maps, %d flipped, %d random rows", maps, flipped_maps,
                         random_rows);
}

absl::StatusOr<std::vector<KeypointMap>> MakeKeypointMaps(
    const KeypointCollection& keypoints, const KeypointMapsOptions& options,
    KeypointMapsSummary* summary) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int n = static_cast<int>(keypoints.keypoints.size());
  const int k_count = keypoints.num_keypoints;
  PairSelectionOptions pair_options;
  pair_options.degree = options.degree;
  pair_options.seed = options.seed;
  using Pairs = std::vector<std::pair<int, int>>;
  CMAPS_ASSIGN_OR_RETURN(const Pairs pairs, SelectPairs(n, pair_options));
  // Which maps are flipped: a seeded shuffle of the pairs.
  std::vector<char> flipped(pairs.size(), 0);
  {
    std::vector<int> order(pairs.size());
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 rng(options.seed);
    std::shuffle(order.begin(), order.end(), rng);
    const int count = static_cast<int>(std::lround(options.flip_fraction * pairs.size()));
    for (int f = 0; f < count; ++f) flipped[order[f]] = 1;
  }
  const int random_rows =
      static_cast<int>(std::lround(options.random_fraction * k_count));
  KeypointMapsSummary local;
  if (summary == nullptr) summary = &local;
  *summary = KeypointMapsSummary();
  std::vector<KeypointMap> maps;
  for (size_t p = 0; p < pairs.size(); ++p) {
    const auto [i, j] = pairs[p];
    KeypointMap map{i, j, std::vector<int>(k_count)};
    if (flipped[p] && keypoints.mirrored[j].empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("shape ", j, " has no mirrored ground truth to flip a map onto"));
    }
    for (int k = 0; k < k_count; ++k) {
      map.image[k] = flipped[p] ? keypoints.mirrored[j][k] : k;
    }
    std::mt19937_64 rng = MapRng(options.seed, i, j);
    std::vector<int> rows(k_count);
    std::iota(rows.begin(), rows.end(), 0);
    std::shuffle(rows.begin(), rows.end(), rng);
    std::uniform_int_distribution<int> other(0, k_count - 2);
    for (int r = 0; r < random_rows; ++r) {
      const int k = rows[r];
      const int draw = other(rng);
      map.image[k] = draw >= map.image[k] ? draw + 1 : draw;  // never the given one
    }
    summary->flipped_maps += flipped[p];
    summary->random_rows += random_rows;
    maps.push_back(std::move(map));
  }
  summary->maps = static_cast<int>(maps.size());
  return maps;
}

std::vector<VertexMap> ToVertexMaps(const KeypointCollection& keypoints,
                                    std::span<const KeypointMap> maps) {
  std::vector<VertexMap> out;
  for (const KeypointMap& map : maps) {
    VertexMap vertex_map;
    vertex_map.source = map.source;
    vertex_map.target = map.target;
    for (size_t k = 0; k < map.image.size(); ++k) {
      if (map.image[k] < 0) continue;
      vertex_map.source_vertices.push_back(keypoints.keypoints[map.source][k]);
      vertex_map.target_vertices.push_back(keypoints.keypoints[map.target][map.image[k]]);
    }
    out.push_back(std::move(vertex_map));
  }
  return out;
}

absl::StatusOr<KeypointMapsAccuracy> EvaluateKeypointMaps(
    std::span<const Shape> shapes, std::span<const ShapeGroundTruth> truth,
    const KeypointCollection& keypoints, std::span<const KeypointMap> maps) {
  const int count = static_cast<int>(maps.size());
  std::vector<ErrorAccumulator> plain(count), symmetric(count);
  std::vector<absl::Status> errors(count);
#pragma omp parallel for schedule(dynamic)
  for (int m = 0; m < count; ++m) {
    const KeypointMap& map = maps[m];
    const int i = map.source, j = map.target;
    const std::vector<int>& cells = keypoints.nearest_keypoint[i];
    std::vector<int> vertex_map(cells.size(), -1);
    for (size_t v = 0; v < cells.size(); ++v) {
      const int image = map.image[cells[v]];
      if (image >= 0) vertex_map[v] = keypoints.keypoints[j][image];
    }
    std::vector<int> keypoint_of(shapes[j].mesh.num_vertices(), -1);
    for (int k = 0; k < keypoints.num_keypoints; ++k) {
      keypoint_of[keypoints.keypoints[j][k]] = k;
    }
    const Eigen::MatrixXf& fields = keypoints.keypoint_distances[j];
    const TargetDistanceFn distances = [&](int v) -> Eigen::VectorXd {
      return fields.row(keypoint_of[v]).transpose().cast<double>();
    };
    absl::StatusOr<MapErrors> result =
        EvaluateVertexMap(vertex_map, truth[i], truth[j], shapes[j].mesh.num_vertices(),
                          shapes[j].scale, distances);
    if (!result.ok()) {
      errors[m] = result.status();
      continue;
    }
    plain[m].Add(result->errors);
    symmetric[m].Add(result->symmetric_errors);
  }
  KeypointMapsAccuracy accuracy;
  ErrorAccumulator all, all_symmetric;
  for (int m = 0; m < count; ++m) {
    CMAPS_RETURN_IF_ERROR(errors[m]);
    all.Merge(plain[m]);
    all_symmetric.Merge(symmetric[m]);
  }
  accuracy.num_pairs = count;
  accuracy.plain = all.Summary();
  accuracy.symmetric = all_symmetric.Summary();
  return accuracy;
}

}  // namespace cmaps::bench
