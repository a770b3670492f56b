// Sample maps made dense through a refined functional map (see dense_map.h).
#include "cmaps/initial/dense_map.h"

#include <omp.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <span>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "initial/internal/nearest_rows.h"

namespace cmaps {
namespace {

using internal::RowMatrixXf;

// Rows `ids` of `basis`, its first k columns.
RowMatrixXf Rows(const Eigen::MatrixXf& basis, std::span<const int> ids, int k) {
  RowMatrixXf out(static_cast<Eigen::Index>(ids.size()), k);
  for (size_t r = 0; r < ids.size(); ++r) out.row(r) = basis.row(ids[r]).head(k);
  return out;
}

// argmin_P |X P - Y|^2 from the normal equations, with the tiny ridge of
// FitFromCorrespondences (functional_map.h) relative to the Gram matrix's scale.
Eigen::MatrixXd Solve(Eigen::MatrixXd gram, const Eigen::MatrixXd& xty) {
  const Eigen::Index k = gram.rows();
  gram.diagonal().array() += 1e-8 * gram.trace() / static_cast<double>(k);
  return Eigen::LDLT<Eigen::MatrixXd>(gram).solve(xty);
}

// For every row of `queries` (k_S columns), the row t of `points` (k_T columns)
// minimising |query - points_t P^T|: the adjoint form of PointMapFromFunctionalMap.
// `pruned`: NearestRowsPruned, else the brute-force NearestRowsFloat (same answer).
std::vector<int> Nearest(const RowMatrixXf& queries, const RowMatrixXf& points,
                         const Eigen::MatrixXd& p, int num_threads, bool pruned) {
  const RowMatrixXf mapped = points * p.transpose().cast<float>();
  if (pruned) return internal::NearestRowsPruned(queries, mapped, num_threads);
  return internal::NearestRowsFloat(queries, mapped, num_threads);
}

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
    const Eigen::MatrixXd x = Rows(source_data.basis, from, k).cast<double>();
    const Eigen::MatrixXd y = Rows(target_data.basis, to, k).cast<double>();
    p = Solve(x.transpose() * x, x.transpose() * y);
  }
  // ZoomOut on the points (functional_map.h): the source points' rows and their Gram
  // matrix once, its leading block at each size.
  const int final_size =
      std::min({options.zoomout.final_size, source_data.size(), target_data.size(),
                static_cast<int>(source_data.points.size())});
  if (k < final_size) {
    const RowMatrixXf x = Rows(source_data.basis, source_data.points, final_size);
    const RowMatrixXf t = Rows(target_data.basis, target_data.points, final_size);
    const Eigen::MatrixXd xd = x.cast<double>();
    const Eigen::MatrixXd gram = xd.transpose() * xd;
    std::vector<int> image_vertices(source_data.points.size());
    while (k < final_size) {
      const std::vector<int> images =
          // Brute force: on 1000 points the pruned search measured no faster.
          Nearest(x.leftCols(k), t.leftCols(k), p, options.num_threads, false);
      for (size_t r = 0; r < images.size(); ++r) {
        image_vertices[r] = target_data.points[images[r]];
      }
      k = std::min(final_size, k + options.zoomout.step);
      const RowMatrixXf y = Rows(target_data.basis, image_vertices, k);
      const Eigen::MatrixXf xty = x.leftCols(k).transpose() * y;
      p = Solve(gram.topLeftCorner(k, k), xty.cast<double>());
    }
  }
  if (!p.allFinite()) return absl::InternalError("ZoomOut produced non-finite values");
  // Every vertex of the source's main component: nearest target vertex.
  const int ks = static_cast<int>(p.rows()), kt = static_cast<int>(p.cols());
  const std::vector<int> images = Nearest(RowMatrixXf(source_data.basis.leftCols(ks)),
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
