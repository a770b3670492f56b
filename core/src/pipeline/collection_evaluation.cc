#include "cmaps/pipeline/collection_evaluation.h"

#include <limits>

#include "absl/strings/str_format.h"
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
    CMAPS_ASSIGN_OR_RETURN(GeodesicDistance geodesics, GeodesicDistance::Create(target.mesh));
    SampleFields fields;
    fields.vertex_to_row_.assign(target.mesh.num_vertices(), -1);
    fields.rows_.resize(target.num_samples());
#pragma omp parallel for schedule(dynamic, 8)
    for (int s = 0; s < target.num_samples(); ++s) {
      const int v = target.samples[s];
      fields.rows_[s] = geodesics.DistancesFrom(std::span<const int>(&v, 1));
    }
    for (int s = 0; s < target.num_samples(); ++s) fields.vertex_to_row_[target.samples[s]] = s;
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
  MapSetAccuracy Result() const {
    return {pairs, plain.Summary(), symmetric.Summary()};
  }
};

absl::Status AddSampleMap(const Shape& source, const Shape& target, const PointMap& map,
                          const ShapeGroundTruth& source_gt, const ShapeGroundTruth& target_gt,
                          const SampleFields& fields, Accumulators* into) {
  CMAPS_ASSIGN_OR_RETURN(const std::vector<int> vertex_map,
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

}  // namespace

std::string CollectionAccuracy::Report(std::span<const Shape> shapes) const {
  std::string report = absl::StrFormat("%-34s %6s %8s %8s %8s %8s %9s\n", "maps", "pairs",
                                       "mean", "<=0.05", "<=0.10", "<=0.25", "sym mean");
  const auto row = [&](const std::string& name, const MapSetAccuracy& a) {
    if (a.num_pairs == 0) return;
    absl::StrAppendFormat(&report, "%-34s %6d %8.4f %7.1f%% %7.1f%% %7.1f%% %9.4f\n", name,
                          a.num_pairs, a.plain.mean, 100 * a.plain.fraction_under_005,
                          100 * a.plain.fraction_under_010, 100 * a.plain.fraction_under_025,
                          a.symmetric.count > 0 ? a.symmetric.mean : NAN);
  };
  row("initial maps", initial);
  row(composition_base >= 0
          ? absl::StrFormat("composition through %s", shapes[composition_base].name)
          : std::string("composition through one base"),
      composition);
  row("consistent maps (network)", consistent);
  return report;
}

absl::StatusOr<CollectionAccuracy> EvaluateCollection(
    const BuiltCollection& collection, std::span<const ShapeGroundTruth> ground_truth) {
  const std::vector<Shape>& shapes = collection.shapes;
  const int n = static_cast<int>(shapes.size());
  if (static_cast<int>(ground_truth.size()) != n) {
    return absl::InvalidArgumentError("one ground truth per shape is needed");
  }
  if (!collection.maps) return absl::FailedPreconditionError("the collection has no network");
  const ConsistentMaps& maps = *collection.maps;
  Accumulators initial, consistent;
  std::vector<Accumulators> composed(maps.base_maps.size());
  for (int j = 0; j < n; ++j) {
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
    if (accuracy.composition_base < 0 || candidate.plain.mean < accuracy.composition.plain.mean) {
      accuracy.composition = candidate;
      accuracy.composition_base = maps.base_maps[b].base;
    }
  }
  return accuracy;
}

}  // namespace cmaps
