// Dense maps from sample maps: a sample map of a moved, re-ordered copy taken from the
// known answer (snapped to samples, so only approximate) must become the vertex
// permutation: exact on most vertices, a fraction of an edge off on average.
#include "cmaps/initial/dense_map.h"

#include <gtest/gtest.h>

#include "initial/test_shapes.h"

namespace cmaps {
namespace {

using initial_testing::MakeShape;
using initial_testing::MovedCopy;
using initial_testing::SymmetricBlob;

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
