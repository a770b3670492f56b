// Dense maps from sample maps: a sample map of a moved, re-ordered copy taken from the
// known answer (snapped to samples, so only approximate) must become the vertex
// permutation: exact on most vertices, a fraction of an edge off on average.
#include "cmaps/initial/dense_map.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <numeric>
#include <utility>

#include "testing/initial_shapes.h"

namespace cmaps {
namespace {

using test::MakeShape;
using test::MovedCopy;
using test::SymmetricBlob;

TEST(DenseMapTest, SampleMapOfMovedCopyBecomesThePermutation) {
  const TriangleMesh blob = SymmetricBlob(4);
  std::vector<int> perm;
  const Shape source = MakeShape(blob, 100);
  const Shape target = MakeShape(MovedCopy(blob, false, 1.7, &perm), 100, 3);
  SpectrumOptions spectrum;
  spectrum.eigen.num_eigenpairs = 60;
  spectrum.operator_size = 30;
  spectrum.num_points = 400;
  auto ss = ComputeShapeSpectrum(source, spectrum);
  auto ts = ComputeShapeSpectrum(target, spectrum);
  ASSERT_TRUE(ss.ok() && ts.ok());
  InitialMap sample_map;
  sample_map.source = 0;
  sample_map.target = 1;
  sample_map.weight = 0.5;
  for (int s = 0; s < source.num_samples(); ++s) {
    sample_map.map.push_back(target.vertex_to_sample[perm[source.samples[s]]]);
  }
  DenseMapOptions options;
  options.zoomout.final_size = 60;
  auto dense = DenseMapFromSampleMap(source, *ss, target, *ts, sample_map, options);
  ASSERT_TRUE(dense.ok()) << dense.status();
  ASSERT_EQ(dense->source_vertices.size(), static_cast<size_t>(blob.num_vertices()));
  EXPECT_EQ(dense->weight, 0.5);
  int exact = 0;
  double error = 0.0;
  for (size_t r = 0; r < dense->source_vertices.size(); ++r) {
    const int v = dense->source_vertices[r];
    exact += dense->target_vertices[r] == perm[v];
    error += (target.mesh.vertices.row(dense->target_vertices[r]) -
              target.mesh.vertices.row(perm[v]))
                 .norm();
  }
  error /= dense->source_vertices.size() * target.scale;
  std::printf("exact %d of %zu, mean error %.5f\n", exact, dense->source_vertices.size(),
              error);
  // Mean edge length is about 0.045 here: the misses are next-door neighbours.
  EXPECT_GE(exact, 0.7 * blob.num_vertices());
  EXPECT_LT(error, 0.01);
}

// The method in double precision, as it was before the per-shape data (full spectra,
// functional_map.h's ZoomOut and nearest neighbours): an independent computation.
std::vector<int> ReferenceDenseMap(const Shape& source, const ShapeSpectrum& ss,
                                   const Shape& target, const ShapeSpectrum& ts,
                                   const InitialMap& sample_map,
                                   const DenseMapOptions& options) {
  std::vector<int> from, to;
  for (int s = 0; s < source.num_samples(); ++s) {
    const int t = sample_map.map[s];
    if (t < 0 || ss.sample_local[s] < 0 || ts.sample_local[t] < 0) continue;
    from.push_back(ss.sample_local[s]);
    to.push_back(ts.sample_local[t]);
  }
  const int k = std::min({options.initial_size, static_cast<int>(from.size()) / 2,
                          ss.basis.size(), ts.basis.size()});
  const Eigen::MatrixXd initial = FitFromCorrespondences(ss, ts, k, from, to);
  const absl::StatusOr<Eigen::MatrixXd> p = ZoomOut(ss, ts, initial, options.zoomout);
  EXPECT_TRUE(p.ok());
  std::vector<int> all_source(ss.laplacian.num_vertices()),
      all_target(ts.laplacian.num_vertices());
  std::iota(all_source.begin(), all_source.end(), 0);
  std::iota(all_target.begin(), all_target.end(), 0);
  const std::vector<int> local =
      PointMapFromFunctionalMap(ss, ts, *p, all_source, all_target);
  std::vector<int> out(local.size());
  for (size_t c = 0; c < local.size(); ++c) {
    out[c] = ts.laplacian.component_vertices[local[c]];
  }
  return out;
}

// A blob and a moved, re-ordered copy with their spectra (80 eigenpairs), and a sample
// map from the known answer with every 7th sample sent to a wrong one, so that ZoomOut
// has work to do; the dense maps refine to 80 functions.
class DenseMapOfAPairTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const TriangleMesh blob = SymmetricBlob(4);
    std::vector<int> perm;
    source = MakeShape(blob, 100);
    target = MakeShape(MovedCopy(blob, false, 1.3, &perm), 100, 5);
    SpectrumOptions spectrum;
    spectrum.eigen.num_eigenpairs = 80;
    spectrum.num_points = 500;
    for (int s = 0; s < source.num_samples(); ++s) {
      const int right = target.vertex_to_sample[perm[source.samples[s]]];
      sample_map.map.push_back(s % 7 == 3 ? (right + 11) % target.num_samples() : right);
    }
    absl::StatusOr<ShapeSpectrum> source_spectrum =
        ComputeShapeSpectrum(source, spectrum);
    absl::StatusOr<ShapeSpectrum> target_spectrum =
        ComputeShapeSpectrum(target, spectrum);
    ASSERT_TRUE(source_spectrum.ok() && target_spectrum.ok());
    ss = *std::move(source_spectrum);
    ts = *std::move(target_spectrum);
    options.zoomout.final_size = 80;
  }

  Shape source;
  Shape target;
  ShapeSpectrum ss;
  ShapeSpectrum ts;
  InitialMap sample_map;
  DenseMapOptions options;
};

// The per-shape data keep the basis in float and the search runs in float: the images
// must be those of the double-precision method but for rare near ties, and those a
// next-door vertex at most.
TEST_F(DenseMapOfAPairTest, FloatDataGiveTheImagesOfTheDoublePrecisionMethod) {
  const auto data = DenseMapFromSampleMap(source, ss, target, ts, sample_map, options);
  ASSERT_TRUE(data.ok()) << data.status();
  const std::vector<int> reference =
      ReferenceDenseMap(source, ss, target, ts, sample_map, options);
  ASSERT_EQ(data->target_vertices.size(), reference.size());
  int same = 0;
  double distance = 0.0;
  for (size_t r = 0; r < reference.size(); ++r) {
    same += data->target_vertices[r] == reference[r];
    distance += (target.mesh.vertices.row(data->target_vertices[r]) -
                 target.mesh.vertices.row(reference[r]))
                    .norm() /
                target.scale;
  }
  std::printf(
      "%d of %zu images equal to the double-precision method's, mean distance %.6f\n",
      same, reference.size(), distance / reference.size());
  EXPECT_GE(same, 0.99 * reference.size());
  EXPECT_LT(distance / reference.size(), 1e-3);  // mean edge length ~0.045
  // The data of both spectra give exactly the same map as the spectra.
  const auto from_data =
      DenseMapFromSampleMap(source, DenseShapeDataFromSpectrum(ss, 80), target,
                            DenseShapeDataFromSpectrum(ts, 80), sample_map, options);
  ASSERT_TRUE(from_data.ok());
  EXPECT_EQ(from_data->target_vertices, data->target_vertices);
  // More threads, the same map.
  options.num_threads = 2;
  const auto threaded =
      DenseMapFromSampleMap(source, ss, target, ts, sample_map, options);
  ASSERT_TRUE(threaded.ok());
  EXPECT_EQ(threaded->target_vertices, data->target_vertices);
  // The brute-force final search, the same map as the pruned one.
  options.num_threads = 1;
  options.pruned_search = false;
  const auto brute = DenseMapFromSampleMap(source, ss, target, ts, sample_map, options);
  ASSERT_TRUE(brute.ok());
  EXPECT_EQ(brute->target_vertices, data->target_vertices);
}

// The calling thread's OpenMP thread count (omp_set_num_threads, OMP_NUM_THREADS) must
// not change the map: the server computes dense maps on pool threads set to 1, a
// client's reference (cmaps-load --verify) on a thread with the machine's count, and
// the two must agree vertex for vertex (docs/SANITIZERS.md: load_test's map 1 -> 0,
// a98b14b's Eigen products on the caller's threads). This mesh is too small to show the
// rounding difference (the same maps without dense_map.cc's ScopedOpenMpThreads, checked
// under ASan): the test guards the property and that the caller's setting is restored.
TEST_F(DenseMapOfAPairTest, TheCallersOpenMpThreadCountDoesNotChangeTheMap) {
  const int saved = omp_get_max_threads();
  std::vector<std::vector<int>> images;
  for (const int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    const auto dense = DenseMapFromSampleMap(source, ss, target, ts, sample_map, options);
    EXPECT_EQ(omp_get_max_threads(), threads);
    ASSERT_TRUE(dense.ok()) << dense.status();
    images.push_back(dense->target_vertices);
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(images[1], images[0]);
  EXPECT_EQ(images[2], images[0]);
}

TEST(DenseMapTest, DataThatDoNotFitTheShapesAreRefused) {
  const Shape shape = MakeShape(SymmetricBlob(3), 20);
  const Shape other = MakeShape(SymmetricBlob(3), 30);
  SpectrumOptions spectrum;
  spectrum.eigen.num_eigenpairs = 30;
  spectrum.operator_size = 20;
  spectrum.num_points = 100;
  const auto data = ComputeDenseShapeData(shape, spectrum, 30);
  ASSERT_TRUE(data.ok());
  InitialMap identity;
  for (int s = 0; s < shape.num_samples(); ++s) identity.map.push_back(s);
  EXPECT_TRUE(DenseMapFromSampleMap(shape, *data, shape, *data, identity).ok());
  // The data of a 20-sample shape given for a 30-sample one.
  InitialMap to_other = identity;
  EXPECT_EQ(DenseMapFromSampleMap(shape, *data, other, *data, to_other).status().code(),
            absl::StatusCode::kInvalidArgument);
  DenseShapeData broken = *data;
  broken.points.push_back(broken.points[0]);
  EXPECT_EQ(DenseMapFromSampleMap(shape, broken, shape, *data, identity).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(DenseMapTest, RejectsMapsThatDoNotFit) {
  const Shape shape = MakeShape(SymmetricBlob(3), 20);
  SpectrumOptions spectrum;
  spectrum.eigen.num_eigenpairs = 30;
  spectrum.operator_size = 20;
  spectrum.num_points = 100;
  auto sp = ComputeShapeSpectrum(shape, spectrum);
  ASSERT_TRUE(sp.ok());
  InitialMap wrong_size;
  wrong_size.map.assign(5, 0);
  EXPECT_FALSE(DenseMapFromSampleMap(shape, *sp, shape, *sp, wrong_size).ok());
  InitialMap out_of_range;
  out_of_range.map.assign(20, 99);
  EXPECT_FALSE(DenseMapFromSampleMap(shape, *sp, shape, *sp, out_of_range).ok());
  InitialMap unmapped;
  unmapped.map.assign(20, kUnmapped);
  EXPECT_FALSE(DenseMapFromSampleMap(shape, *sp, shape, *sp, unmapped).ok());
}

}  // namespace
}  // namespace cmaps
