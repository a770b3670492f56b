// Accuracy of a built collection against ground truth (see collection_evaluation.h).
#include "cmaps/pipeline/collection_evaluation.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/random_subset.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/eval/map_evaluation.h"
#include "cmaps/shape/geodesic_distance.h"

namespace cmaps {
namespace {

// Geodesic fields of a target shape from its samples, computed once per target and
// shared by every source (sample-level maps only ever land on samples).
class SampleFields {
 public:
  static absl::StatusOr<SampleFields> Create(const Shape& target) {
    CMAPS_ASSIGN_OR_RETURN(GeodesicDistance geodesics,
                           GeodesicDistance::Create(target.mesh));
    SampleFields fields;
    fields.vertex_to_row_.assign(target.mesh.num_vertices(), -1);
    fields.rows_.resize(target.num_samples());
#pragma omp parallel for schedule(dynamic, 8)
    for (int s = 0; s < target.num_samples(); ++s) {
      const int v = target.samples[s];
      fields.rows_[s] = geodesics.DistancesFrom(std::span<const int>(&v, 1));
    }
    for (int s = 0; s < target.num_samples(); ++s)
      fields.vertex_to_row_[target.samples[s]] = s;
    fields.geodesics_ = std::make_unique<GeodesicDistance>(std::move(geodesics));
    return fields;
  }
  Eigen::VectorXd From(int vertex) const {
    const int row = vertex_to_row_[vertex];
    if (row >= 0) return rows_[row];
    return geodesics_->DistancesFrom(std::span<const int>(&vertex, 1));
  }

 private:
  std::unique_ptr<GeodesicDistance> geodesics_;
  std::vector<int> vertex_to_row_;
  std::vector<Eigen::VectorXd> rows_;
};

struct Accumulators {
  ErrorAccumulator plain, symmetric;
  int pairs = 0;
  MapSetAccuracy Result() const { return {pairs, plain.Summary(), symmetric.Summary()}; }
};

absl::Status AddSampleMap(const Shape& source, const Shape& target, const PointMap& map,
                          const ShapeGroundTruth& source_gt,
                          const ShapeGroundTruth& target_gt, const SampleFields& fields,
                          Accumulators* into) {
  CMAPS_ASSIGN_OR_RETURN(
      const std::vector<int> vertex_map,
      SampleMapToVertexMap(source.vertex_to_sample, map, target.samples));
  CMAPS_ASSIGN_OR_RETURN(
      const MapErrors errors,
      EvaluateVertexMap(vertex_map, source_gt, target_gt, target.mesh.num_vertices(),
                        target.scale, [&](int v) { return fields.From(v); }));
  into->plain.Add(errors.errors);
  into->symmetric.Add(errors.symmetric_errors);
  ++into->pairs;
  return absl::OkStatus();
}

PointMap Compose(const PointMap& first, const PointMap& second) {
  PointMap composed(first.size(), kUnmapped);
  for (size_t s = 0; s < first.size(); ++s) {
    if (first[s] != kUnmapped) composed[s] = second[first[s]];
  }
  return composed;
}

// One dense row: the maps of `source`, accumulated into `into`.
struct DenseSet {
  DenseMapSource source;
  Accumulators* into;
};

// The dense rows for one target j: every source's dense map of every set read at the
// template points, errors from geodesic fields solved at the ground-truth vertices of j
// (see the header: one solve per distinct ground-truth vertex, shared by every source
// and every set).
absl::Status AddDenseMapsInto(const BuiltCollection& collection,
                              std::span<const ShapeGroundTruth> ground_truth,
                              const CollectionDenseData& data,
                              std::span<const DenseSet> sets, int j,
                              const CollectionEvaluationOptions& options,
                              ProgressSink& progress) {
  const std::vector<Shape>& shapes = collection.shapes;
  const int n = static_cast<int>(shapes.size());
  const Shape& target = shapes[j];
  const ShapeGroundTruth& target_gt = ground_truth[j];
  const int k_points = target_gt.num_template_points();
  const int nt = target.mesh.num_vertices();
  const auto check = [&](const std::vector<int>& ids, int num_vertices, int shape) {
    if (static_cast<int>(ids.size()) != k_points) {
      return absl::InvalidArgumentError(
          absl::StrCat("ground truth of ", shapes[shape].name, " has ", ids.size(),
                       " template points, expected ", k_points));
    }
    for (const int v : ids) {
      if (v < 0 || v >= num_vertices) {
        return absl::InvalidArgumentError(absl::StrCat(
            "ground truth of ", shapes[shape].name, ": vertex ", v, " out of range"));
      }
    }
    return absl::OkStatus();
  };
  CMAPS_RETURN_IF_ERROR(check(target_gt.template_to_vertex, nt, j));
  const bool mirrored = target_gt.template_to_vertex_mirrored.has_value();
  if (mirrored)
    CMAPS_RETURN_IF_ERROR(check(*target_gt.template_to_vertex_mirrored, nt, j));

  // images[p][k]: the dense image of template point k under evaluated map p, which
  // belongs to the set owner[p].
  std::vector<std::vector<int>> images;
  std::vector<Accumulators*> owner;
  for (const DenseSet& set : sets) {
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      if (set.source == DenseMapSource::kInitial &&
          collection.initial->Find(i, j) == nullptr) {
        continue;  // only the pairs M_init has
      }
      CMAPS_RETURN_IF_ERROR(
          check(ground_truth[i].template_to_vertex, shapes[i].mesh.num_vertices(), i));
      pairs.emplace_back(i, j);
    }
    const size_t first = images.size();
    images.resize(first + pairs.size());
    owner.insert(owner.end(), pairs.size(), set.into);
    CMAPS_RETURN_IF_ERROR(
        ForEachDenseMap(collection, data, pairs, set.source, options.dense, progress,
                        [&](int p, const std::vector<int>& map) {
                          const std::vector<int>& source_points =
                              ground_truth[pairs[p].first].template_to_vertex;
                          std::vector<int>& image = images[first + p];
                          image.resize(k_points);
                          for (int k = 0; k < k_points; ++k)
                            image[k] = map[source_points[k]];
                          return absl::OkStatus();
                        }));
  }
  if (images.empty()) return absl::OkStatus();

  // Template points grouped by their ground-truth vertex (plain) and mirror vertex.
  std::vector<int> field_of_vertex(nt, -1);
  std::vector<int> field_vertices;
  const auto field = [&](int v) {
    if (field_of_vertex[v] < 0) {
      field_of_vertex[v] = static_cast<int>(field_vertices.size());
      field_vertices.push_back(v);
    }
    return field_of_vertex[v];
  };
  std::vector<std::vector<int>> plain_points,
      mirror_points;  // per field: template points
  const auto add_point = [&](std::vector<std::vector<int>>& lists, int f, int k) {
    if (f >= static_cast<int>(lists.size())) lists.resize(f + 1);
    lists[f].push_back(k);
  };
  for (int k = 0; k < k_points; ++k) {
    add_point(plain_points, field(target_gt.template_to_vertex[k]), k);
    if (mirrored)
      add_point(mirror_points, field((*target_gt.template_to_vertex_mirrored)[k]), k);
  }
  const int num_fields = static_cast<int>(field_vertices.size());
  plain_points.resize(num_fields);
  mirror_points.resize(num_fields);

  CMAPS_ASSIGN_OR_RETURN(const GeodesicDistance geodesics,
                         GeodesicDistance::Create(target.mesh));
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> plain(images.size(),
                                         std::vector<double>(k_points, inf));
  std::vector<std::vector<double>> mirror(mirrored ? images.size() : 0,
                                          std::vector<double>(k_points, inf));
  std::atomic<bool> cancelled{false};
#pragma omp parallel for schedule(dynamic, 16) num_threads(options.dense.num_threads)
  for (int f = 0; f < num_fields; ++f) {
    if (cancelled.load() || progress.Cancelled()) {
      cancelled.store(true);
      continue;
    }
    const int v = field_vertices[f];
    const Eigen::VectorXd d = geodesics.DistancesFrom(std::span<const int>(&v, 1));
    // Each template point belongs to exactly one plain and one mirror field: no two
    // threads write the same entry.
    for (size_t p = 0; p < images.size(); ++p) {
      for (const int k : plain_points[f]) plain[p][k] = d[images[p][k]] / target.scale;
      if (mirrored) {
        for (const int k : mirror_points[f])
          mirror[p][k] = d[images[p][k]] / target.scale;
      }
    }
  }
  if (cancelled.load()) return absl::CancelledError("dense evaluation cancelled");
  for (size_t p = 0; p < images.size(); ++p) {
    Accumulators* into = owner[p];
    into->plain.Add(plain[p]);
    if (mirrored) {
      for (int k = 0; k < k_points; ++k)
        mirror[p][k] = std::min(mirror[p][k], plain[p][k]);
      into->symmetric.Add(mirror[p]);
    }
    ++into->pairs;
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status CollectionEvaluationOptions::Validate() const {
  if (max_targets < 0) return absl::InvalidArgumentError("max_targets must be >= 0");
  return dense_vertex_maps ? dense.Validate() : absl::OkStatus();
}

std::string CollectionAccuracy::Report(std::span<const Shape> shapes) const {
  std::string report = absl::StrFormat("%-34s %6s %8s %8s %8s %8s %9s\n", "maps", "pairs",
                                       "mean", "<=0.05", "<=0.10", "<=0.25", "sym mean");
  const auto row = [&](const std::string& name, const MapSetAccuracy& a) {
    if (a.num_pairs == 0) return;
    absl::StrAppendFormat(
        &report, "%-34s %6d %8.4f %7.1f%% %7.1f%% %7.1f%% %9.4f\n", name, a.num_pairs,
        a.plain.mean, 100 * a.plain.fraction_under_005, 100 * a.plain.fraction_under_010,
        100 * a.plain.fraction_under_025, a.symmetric.count > 0 ? a.symmetric.mean : NAN);
  };
  row("initial maps", initial);
  row(composition_base >= 0
          ? absl::StrFormat("composition through %s", shapes[composition_base].name)
          : std::string("composition through one base"),
      composition);
  row("consistent maps (network)", consistent);
  row("initial maps, dense vertices", initial_dense);
  row("consistent maps, dense vertices", consistent_dense);
  return report;
}

absl::StatusOr<CollectionAccuracy> EvaluateCollection(
    const BuiltCollection& collection, std::span<const ShapeGroundTruth> ground_truth,
    const CollectionEvaluationOptions& options, ProgressSink* progress) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const std::vector<Shape>& shapes = collection.shapes;
  const int n = static_cast<int>(shapes.size());
  if (static_cast<int>(ground_truth.size()) != n) {
    return absl::InvalidArgumentError("one ground truth per shape is needed");
  }
  if (!collection.maps)
    return absl::FailedPreconditionError("the collection has no network");
  const ConsistentMaps& maps = *collection.maps;
  Accumulators initial, consistent;
  std::vector<Accumulators> composed(maps.base_maps.size());
  const int evaluated = options.max_targets > 0 ? options.max_targets : n;
  for (const int j : RandomSubset(n, evaluated, options.target_seed)) {
    CMAPS_ASSIGN_OR_RETURN(const SampleFields fields, SampleFields::Create(shapes[j]));
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      const auto add = [&](const PointMap& map, Accumulators* into) {
        return AddSampleMap(shapes[i], shapes[j], map, ground_truth[i], ground_truth[j],
                            fields, into);
      };
      if (collection.initial) {
        if (const InitialMap* map = collection.initial->Find(i, j)) {
          CMAPS_RETURN_IF_ERROR(add(map->map, &initial));
        }
      }
      CMAPS_ASSIGN_OR_RETURN(const PointMap phi, maps.network.MapSamples(i, j));
      CMAPS_RETURN_IF_ERROR(add(phi, &consistent));
      for (size_t b = 0; b < maps.base_maps.size(); ++b) {
        const BaseMaps& base = maps.base_maps[b];
        PointMap through;
        if (i == base.base) {
          through = base.x[j];
        } else if (j == base.base) {
          through = base.y[i];
        } else {
          through = Compose(base.y[i], base.x[j]);
        }
        CMAPS_RETURN_IF_ERROR(add(through, &composed[b]));
      }
    }
  }
  CollectionAccuracy accuracy;
  accuracy.initial = initial.Result();
  accuracy.consistent = consistent.Result();
  for (size_t b = 0; b < composed.size(); ++b) {
    const MapSetAccuracy candidate = composed[b].Result();
    if (accuracy.composition_base < 0 ||
        candidate.plain.mean < accuracy.composition.plain.mean) {
      accuracy.composition = candidate;
      accuracy.composition_base = maps.base_maps[b].base;
    }
  }
  if (options.dense_vertex_maps) {
    NullProgress null_progress;
    ProgressSink& sink = progress != nullptr ? *progress : null_progress;
    // The collection's own data when it has them (a build, a snapshot), else computed.
    std::optional<CollectionDenseData> computed;
    if (!collection.dense_data) {
      std::vector<int> all(n);
      for (int s = 0; s < n; ++s) all[s] = s;
      CMAPS_ASSIGN_OR_RETURN(
          computed, ComputeCollectionDenseData(collection, all, options.dense, sink));
    }
    const CollectionDenseData& data = computed ? *computed : *collection.dense_data;
    Accumulators dense, initial_dense;
    std::vector<DenseSet> sets = {{DenseMapSource::kNetwork, &dense}};
    if (collection.initial) sets.push_back({DenseMapSource::kInitial, &initial_dense});
    for (int j = 0; j < n; ++j) {
      CMAPS_RETURN_IF_ERROR(
          AddDenseMapsInto(collection, ground_truth, data, sets, j, options, sink));
    }
    accuracy.consistent_dense = dense.Result();
    accuracy.initial_dense = initial_dense.Result();
  }
  return accuracy;
}

}  // namespace cmaps
