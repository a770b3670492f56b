// Sample maps made dense through a refined functional map (see dense_map.h).
#include "cmaps/initial/dense_map.h"

#include <omp.h>

#include <algorithm>
#include <span>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "initial/internal/nearest_rows.h"
#include "initial/internal/spectral_zoomout.h"

namespace cmaps {
namespace {

using internal::RowMatrixXf;

// Eigen's matrix products run on OpenMP threads, as many as omp_get_max_threads()
// unless told otherwise: on a busy machine those threads wait for each other and spin
// (docs/RESULTS.md), and their rounding can depend on how many there are. A dense map
// runs its products on one thread (the searches take options.num_threads through their
// own clause), so its images depend neither on the machine's cores nor on num_threads.
// The setting belongs to the calling thread (OpenMP's nthreads-var); it is restored.
class ScopedOpenMpThreads {
 public:
  explicit ScopedOpenMpThreads(int threads) : saved_(omp_get_max_threads()) {
    omp_set_num_threads(threads);
  }
  ~ScopedOpenMpThreads() { omp_set_num_threads(saved_); }
  ScopedOpenMpThreads(const ScopedOpenMpThreads&) = delete;
  ScopedOpenMpThreads& operator=(const ScopedOpenMpThreads&) = delete;

 private:
  int saved_;
};

}  // namespace

absl::Status DenseMapOptions::Validate() const {
  if (initial_size < 2 || initial_size > 500) {
    return absl::InvalidArgumentError("initial_size must be in [2, 500]");
  }
  if (num_threads < 1 || num_threads > 1024) {
    return absl::InvalidArgumentError("num_threads must be in [1, 1024]");
  }
  return zoomout.Validate();
}

absl::StatusOr<VertexMap> DenseMapFromSampleMap(const Shape& source,
                                                const DenseShapeData& source_data,
                                                const Shape& target,
                                                const DenseShapeData& target_data,
                                                const InitialMap& sample_map,
                                                const DenseMapOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (static_cast<int>(sample_map.map.size()) != source.num_samples()) {
    return absl::InvalidArgumentError(
        absl::StrCat("sample map does not fit shape ", source.name));
  }
  const auto fits = [](const Shape& shape, const DenseShapeData& data) -> absl::Status {
    const absl::Status status =
        data.Validate(shape.mesh.num_vertices(), shape.num_samples());
    if (status.ok()) return status;
    return absl::InvalidArgumentError(absl::StrCat("dense-map data do not fit shape ",
                                                   shape.name, ": ", status.message()));
  };
  CMAPS_RETURN_IF_ERROR(fits(source, source_data));
  CMAPS_RETURN_IF_ERROR(fits(target, target_data));
  const ScopedOpenMpThreads one_thread_products(1);
  std::vector<int> from, to;
  for (int s = 0; s < source.num_samples(); ++s) {
    const int t = sample_map.map[s];
    if (t < 0) continue;
    if (t >= target.num_samples()) {
      return absl::InvalidArgumentError(
          absl::StrCat("sample image ", t, " out of range"));
    }
    const int a = source_data.sample_local[s], b = target_data.sample_local[t];
    if (a >= 0 && b >= 0) {
      from.push_back(a);
      to.push_back(b);
    }
  }
  if (from.size() < 4) {
    return absl::InvalidArgumentError(
        "fewer than 4 mapped samples on the main components");
  }
  // The initial fit to the sample correspondences.
  int k = std::max(2, std::min({options.initial_size, static_cast<int>(from.size()) / 2,
                                source_data.size(), target_data.size()}));
  Eigen::MatrixXd p;
  {
    const Eigen::MatrixXd x =
        internal::BasisRows(source_data.basis, from, k).cast<double>();
    const Eigen::MatrixXd y =
        internal::BasisRows(target_data.basis, to, k).cast<double>();
    p = internal::SolveNormalEquations(x.transpose() * x, x.transpose() * y);
  }
  // ZoomOut on the points (functional_map.h).
  const int final_size =
      std::min({options.zoomout.final_size, source_data.size(), target_data.size(),
                static_cast<int>(source_data.points.size())});
  if (k < final_size) {
    p = internal::ZoomOutOnRows(
        internal::BasisRows(source_data.basis, source_data.points, final_size),
        internal::BasisRows(target_data.basis, target_data.points, final_size), p,
        final_size, options.zoomout.step, options.num_threads);
  }
  if (!p.allFinite()) return absl::InternalError("ZoomOut produced non-finite values");
  // Every vertex of the source's main component: nearest target vertex.
  const int ks = static_cast<int>(p.rows()), kt = static_cast<int>(p.cols());
  const std::vector<int> images =
      internal::NearestMappedRows(RowMatrixXf(source_data.basis.leftCols(ks)),
                                  RowMatrixXf(target_data.basis.leftCols(kt)), p,
                                  options.num_threads, options.pruned_search);
  const int ns = source_data.num_vertices();
  VertexMap out;
  out.source = sample_map.source;
  out.target = sample_map.target;
  out.weight = sample_map.weight;
  out.source_vertices = source_data.component_vertices;
  out.target_vertices.resize(ns);
  for (int c = 0; c < ns; ++c) {
    out.target_vertices[c] = target_data.component_vertices[images[c]];
  }
  return out;
}

absl::StatusOr<VertexMap> DenseMapFromSampleMap(const Shape& source,
                                                const ShapeSpectrum& source_spectrum,
                                                const Shape& target,
                                                const ShapeSpectrum& target_spectrum,
                                                const InitialMap& sample_map,
                                                const DenseMapOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int size = options.zoomout.final_size;
  return DenseMapFromSampleMap(source, DenseShapeDataFromSpectrum(source_spectrum, size),
                               target, DenseShapeDataFromSpectrum(target_spectrum, size),
                               sample_map, options);
}

}  // namespace cmaps
