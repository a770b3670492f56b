// Dense vertex maps of a built network (see dense_maps.h).
#include "cmaps/pipeline/dense_maps.h"

#include <algorithm>
#include <atomic>
#include <string>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {

absl::Status DenseMapsOptions::Validate() const {
  CMAPS_RETURN_IF_ERROR(spectrum.Validate());
  CMAPS_RETURN_IF_ERROR(dense.Validate());
  if (num_threads < 1 || num_threads > 1024) {
    return absl::InvalidArgumentError("num_threads must be in [1, 1024]");
  }
  return absl::OkStatus();
}

std::vector<int> ShapesOfPairs(std::span<const std::pair<int, int>> pairs) {
  std::vector<int> shapes;
  for (const auto& [i, j] : pairs) {
    shapes.push_back(i);
    shapes.push_back(j);
  }
  std::sort(shapes.begin(), shapes.end());
  shapes.erase(std::unique(shapes.begin(), shapes.end()), shapes.end());
  return shapes;
}

namespace {

// `compute(shape)` for every shape of `shapes` (see ComputeCollectionDenseData), into
// one slot per collection shape.
template <typename T, typename Compute>
absl::StatusOr<std::vector<std::optional<T>>> ComputePerShape(
    const BuiltCollection& collection, std::span<const int> shapes,
    const DenseMapsOptions& options, ProgressSink& progress, const Compute& compute) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int n = static_cast<int>(collection.shapes.size());
  std::vector<int> todo(shapes.begin(), shapes.end());
  for (const int s : todo) {
    if (s < 0 || s >= n) {
      return absl::InvalidArgumentError(
          absl::StrCat("shape index ", s, " out of range [0, ", n, ")"));
    }
  }
  std::sort(todo.begin(), todo.end());
  todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
  const int count = static_cast<int>(todo.size());
  std::vector<std::optional<T>> out(n);
  std::vector<absl::Status> errors(count);
  std::atomic<int> done{0};
  std::atomic<bool> cancelled{false};
  progress.BeginStage("spectra", count);
#pragma omp parallel for schedule(dynamic, 1) num_threads(options.num_threads)
  for (int t = 0; t < count; ++t) {
    if (cancelled.load() || progress.Cancelled()) {
      cancelled.store(true);
      continue;
    }
    absl::StatusOr<T> result = compute(collection.shapes[todo[t]]);
    if (result.ok()) {
      out[todo[t]] = *std::move(result);
    } else {
      errors[t] = result.status();
    }
    const int finished = ++done;
#pragma omp critical(cmaps_dense_progress)
    progress.Advance(finished);
  }
  if (cancelled.load()) return absl::CancelledError("spectra cancelled");
  for (int t = 0; t < count; ++t) {
    if (!errors[t].ok()) {
      return absl::Status(errors[t].code(),
                          absl::StrCat("shape ", collection.shapes[todo[t]].name, ": ",
                                       errors[t].message()));
    }
  }
  return out;
}

}  // namespace

absl::StatusOr<CollectionDenseData> ComputeCollectionDenseData(
    const BuiltCollection& collection, std::span<const int> shapes,
    const DenseMapsOptions& options, ProgressSink& progress) {
  CollectionDenseData out;
  CMAPS_ASSIGN_OR_RETURN(
      out.shapes, ComputePerShape<DenseShapeData>(
                      collection, shapes, options, progress, [&](const Shape& shape) {
                        return ComputeDenseShapeData(shape, options.spectrum,
                                                     options.dense.zoomout.final_size);
                      }));
  return out;
}

const ShapeSpectrum* CollectionSpectra::Find(int shape) const {
  if (shape < 0 || shape >= static_cast<int>(spectra.size()) || !spectra[shape]) {
    return nullptr;
  }
  return &*spectra[shape];
}

absl::StatusOr<CollectionSpectra> ComputeCollectionSpectra(
    const BuiltCollection& collection, std::span<const int> shapes,
    const DenseMapsOptions& options, ProgressSink& progress) {
  CollectionSpectra out;
  CMAPS_ASSIGN_OR_RETURN(
      out.spectra, ComputePerShape<ShapeSpectrum>(
                       collection, shapes, options, progress, [&](const Shape& shape) {
                         return ComputeShapeSpectrum(shape, options.spectrum);
                       }));
  return out;
}

absl::Status AddDenseData(BuiltCollection& collection, const DenseMapsOptions& options,
                          ProgressSink& progress) {
  if (collection.dense_data) return absl::OkStatus();
  std::vector<int> all(collection.shapes.size());
  for (size_t s = 0; s < all.size(); ++s) all[s] = static_cast<int>(s);
  CMAPS_ASSIGN_OR_RETURN(collection.dense_data,
                         ComputeCollectionDenseData(collection, all, options, progress));
  return absl::OkStatus();
}

absl::StatusOr<std::vector<int>> DenseVertexMap(const Shape& source,
                                                const DenseShapeData& source_data,
                                                const Shape& target,
                                                const DenseShapeData& target_data,
                                                const PointMap& sample_map,
                                                const DenseMapOptions& options) {
  InitialMap map;
  map.map = sample_map;
  CMAPS_ASSIGN_OR_RETURN(
      const VertexMap dense,
      DenseMapFromSampleMap(source, source_data, target, target_data, map, options));
  const int nv = source.mesh.num_vertices();
  const int nt = target.mesh.num_vertices();
  if (static_cast<int>(source.vertex_to_sample.size()) != nv) {
    return absl::InvalidArgumentError(
        absl::StrCat("shape ", source.name, ": vertex_to_sample does not fit the mesh"));
  }
  std::vector<int> out(nv, -1);
  for (size_t r = 0; r < dense.source_vertices.size(); ++r) {
    const int v = dense.source_vertices[r], t = dense.target_vertices[r];
    if (v < 0 || v >= nv || t < 0 || t >= nt) {
      return absl::InternalError("dense map row out of range");
    }
    out[v] = t;
  }
  // Vertices without a spectral image: the image of their nearest sample, or the dense
  // image of that sample's vertex when the sample is unmapped.
  for (int v = 0; v < nv; ++v) {
    if (out[v] >= 0) continue;
    const int s = source.vertex_to_sample[v];
    if (s < 0 || s >= source.num_samples()) {
      return absl::InvalidArgumentError(
          absl::StrCat("shape ", source.name, ": vertex ", v, " has no valid sample"));
    }
    const int image = sample_map[s];
    if (image >= 0) {
      out[v] = target.samples[image];  // in range: checked by DenseMapFromSampleMap
    } else {
      out[v] = out[source.samples[s]];
    }
    if (out[v] < 0) {
      return absl::InternalError(
          absl::StrCat("shape ", source.name, ": sample ", s, " has no dense image"));
    }
  }
  return out;
}

absl::StatusOr<std::vector<int>> DenseVertexMap(const Shape& source,
                                                const ShapeSpectrum& source_spectrum,
                                                const Shape& target,
                                                const ShapeSpectrum& target_spectrum,
                                                const PointMap& sample_map,
                                                const DenseMapOptions& options) {
  const int size = options.zoomout.final_size;
  return DenseVertexMap(source, DenseShapeDataFromSpectrum(source_spectrum, size), target,
                        DenseShapeDataFromSpectrum(target_spectrum, size), sample_map,
                        options);
}

namespace {

// FailedPrecondition unless the collection holds the maps of `source`.
absl::Status CheckHasMaps(const BuiltCollection& collection, DenseMapSource source) {
  if (source == DenseMapSource::kNetwork && !collection.maps) {
    return absl::FailedPreconditionError("the collection has no network");
  }
  if (source == DenseMapSource::kInitial && !collection.initial) {
    return absl::FailedPreconditionError("the collection has no initial maps");
  }
  return absl::OkStatus();
}

// The sample map of `source` for the pair (i, j), i != j, indices and CheckHasMaps
// checked.
absl::StatusOr<PointMap> SampleMapOf(const BuiltCollection& collection,
                                     DenseMapSource source, int i, int j) {
  if (source == DenseMapSource::kNetwork)
    return collection.maps->network.MapSamples(i, j);
  const InitialMap* map = collection.initial->Find(i, j);
  if (map == nullptr) {
    return absl::NotFoundError(absl::StrCat("no initial map ", collection.shapes[i].name,
                                            " -> ", collection.shapes[j].name));
  }
  return map->map;
}

absl::StatusOr<std::vector<int>> DenseMapOf(const BuiltCollection& collection,
                                            const CollectionDenseData& data,
                                            DenseMapSource which, int i, int j,
                                            const DenseMapOptions& options) {
  const int n = static_cast<int>(collection.shapes.size());
  if (i < 0 || i >= n || j < 0 || j >= n) {
    return absl::InvalidArgumentError(
        absl::StrCat("shape pair (", i, ", ", j, ") out of range [0, ", n, ")"));
  }
  CMAPS_RETURN_IF_ERROR(CheckHasMaps(collection, which));
  const Shape& source = collection.shapes[i];
  const Shape& target = collection.shapes[j];
  if (i == j) {
    std::vector<int> identity(source.mesh.num_vertices());
    for (int v = 0; v < source.mesh.num_vertices(); ++v) identity[v] = v;
    return identity;
  }
  const DenseShapeData* source_data = data.Find(i);
  const DenseShapeData* target_data = data.Find(j);
  if (source_data == nullptr || target_data == nullptr) {
    return absl::FailedPreconditionError(absl::StrCat(
        "no dense-map data of shape ", (source_data == nullptr ? source : target).name,
        " (a snapshot written without them: see AddDenseData)"));
  }
  CMAPS_ASSIGN_OR_RETURN(const PointMap phi, SampleMapOf(collection, which, i, j));
  return DenseVertexMap(source, *source_data, target, *target_data, phi, options);
}

}  // namespace

absl::StatusOr<std::vector<int>> DenseNetworkMap(const BuiltCollection& collection, int i,
                                                 int j, const DenseMapOptions& options) {
  static const CollectionDenseData* const kNone = new CollectionDenseData;
  return DenseMapOf(collection, collection.dense_data ? *collection.dense_data : *kNone,
                    DenseMapSource::kNetwork, i, j, options);
}

absl::StatusOr<std::vector<int>> DenseNetworkMap(const BuiltCollection& collection,
                                                 const CollectionDenseData& data, int i,
                                                 int j, const DenseMapOptions& options) {
  return DenseMapOf(collection, data, DenseMapSource::kNetwork, i, j, options);
}

absl::StatusOr<std::vector<int>> DenseNetworkMap(const BuiltCollection& collection,
                                                 const CollectionSpectra& spectra, int i,
                                                 int j, const DenseMapOptions& options) {
  // Only the two shapes' data, converted.
  CollectionDenseData data;
  data.shapes.resize(spectra.spectra.size());
  for (const int s : {i, j}) {
    if (const ShapeSpectrum* spectrum = spectra.Find(s)) {
      data.shapes[s] = DenseShapeDataFromSpectrum(*spectrum, options.zoomout.final_size);
    }
  }
  return DenseMapOf(collection, data, DenseMapSource::kNetwork, i, j, options);
}

absl::StatusOr<std::vector<int>> DenseInitialMap(const BuiltCollection& collection,
                                                 const CollectionDenseData& data, int i,
                                                 int j, const DenseMapOptions& options) {
  return DenseMapOf(collection, data, DenseMapSource::kInitial, i, j, options);
}

absl::Status ForEachDenseNetworkMap(
    const BuiltCollection& collection, const CollectionDenseData& data,
    std::span<const std::pair<int, int>> pairs, const DenseMapsOptions& options,
    ProgressSink& progress,
    const std::function<absl::Status(int pair, const std::vector<int>& map)>& consume) {
  return ForEachDenseMap(collection, data, pairs, DenseMapSource::kNetwork, options,
                         progress, consume);
}

absl::Status ForEachDenseMap(
    const BuiltCollection& collection, const CollectionDenseData& data,
    std::span<const std::pair<int, int>> pairs, DenseMapSource source,
    const DenseMapsOptions& options, ProgressSink& progress,
    const std::function<absl::Status(int pair, const std::vector<int>& map)>& consume) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int num_pairs = static_cast<int>(pairs.size());
  // A few maps per thread per block: enough to keep the threads busy despite uneven
  // pair costs, few enough that a block of large meshes stays small in memory.
  const int block = 4 * options.num_threads;
  std::vector<absl::StatusOr<std::vector<int>>> maps(
      block, absl::StatusOr<std::vector<int>>(absl::UnknownError("not run")));
  std::atomic<bool> cancelled{false};
  std::atomic<int> done{0};
  progress.BeginStage("dense maps", num_pairs);
  for (int start = 0; start < num_pairs; start += block) {
    const int count = std::min(block, num_pairs - start);
#pragma omp parallel for schedule(dynamic, 1) num_threads(options.num_threads)
    for (int b = 0; b < count; ++b) {
      if (cancelled.load() || progress.Cancelled()) {
        cancelled.store(true);
        continue;
      }
      const auto [i, j] = pairs[start + b];
      maps[b] = DenseMapOf(collection, data, source, i, j, options.dense);
      const int finished = ++done;
#pragma omp critical(cmaps_dense_progress)
      progress.Advance(finished);
    }
    if (cancelled.load()) return absl::CancelledError("dense maps cancelled");
    for (int b = 0; b < count; ++b) {
      const auto [i, j] = pairs[start + b];
      if (!maps[b].ok()) {
        const absl::Status& status = maps[b].status();
        const int n = static_cast<int>(collection.shapes.size());
        const bool named = i >= 0 && i < n && j >= 0 && j < n;
        return absl::Status(
            status.code(),
            absl::StrCat("dense map ",
                         named ? absl::StrCat(collection.shapes[i].name, " -> ",
                                              collection.shapes[j].name)
                               : absl::StrCat(i, " -> ", j),
                         ": ", status.message()));
      }
      CMAPS_RETURN_IF_ERROR(consume(start + b, *maps[b]));
      maps[b] = absl::UnknownError("consumed");  // frees the map
    }
  }
  return absl::OkStatus();
}

}  // namespace cmaps
