// Preprocessing of one shape (Sec. 2.1) at M = 512: the whole PreprocessShape with 1
// and 2 OpenMP threads, and its two parts (one fast-marching solve; the sequential
// farthest-point sampling with pruned solves). Shapes: a generated lumpy sphere of
// 4842 vertices, and FAUST tr_reg_000 (~5k vertices) when ../shared/data is present.
// Goal: PreprocessShape under 1 s on one core.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cmaps/mesh/mesh_io.h"
#include "cmaps/shape/farthest_point_sampling.h"
#include "cmaps/shape/geodesic_distance.h"
#include "cmaps/shape/shape.h"
#include "testing/meshes.h"

namespace cmaps {
namespace {

constexpr int kSamples = 512;

void BM_PreprocessShape(benchmark::State& state, const TriangleMesh* mesh) {
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  for (auto _ : state) {
    absl::StatusOr<Shape> shape = PreprocessShape(*mesh, {.num_samples = kSamples});
    if (!shape.ok()) {
      state.SkipWithError(std::string(shape.status().message()).c_str());
      return;
    }
    benchmark::DoNotOptimize(shape->distances.data());
  }
  state.counters["vertices"] = mesh->num_vertices();
  state.counters["threads"] = threads;
}

void BM_SingleSourceSolve(benchmark::State& state, const TriangleMesh* mesh) {
  const GeodesicDistance geodesic = GeodesicDistance::Create(*mesh).value();
  GeodesicDistance::Workspace ws;
  Eigen::VectorXd d;
  int source = 0;
  for (auto _ : state) {
    const int src[1] = {source};
    geodesic.DistancesFrom(src, &d, &ws);
    benchmark::DoNotOptimize(d.data());
    source = (source + 97) % mesh->num_vertices();
  }
  state.counters["vertices"] = mesh->num_vertices();
}

void BM_FarthestPointSampling(benchmark::State& state, const TriangleMesh* mesh) {
  const GeodesicDistance geodesic = GeodesicDistance::Create(*mesh).value();
  std::vector<int> all(mesh->num_vertices());
  for (int v = 0; v < mesh->num_vertices(); ++v) all[v] = v;
  for (auto _ : state) {
    absl::StatusOr<FarthestPointSamples> fps =
        GeodesicFarthestPointSampling(geodesic, all, {.num_samples = kSamples});
    benchmark::DoNotOptimize(fps->samples.data());
  }
}

void Register(const std::string& name, const TriangleMesh* mesh) {
  benchmark::RegisterBenchmark(("PreprocessShape/" + name).c_str(), BM_PreprocessShape,
                               mesh)
      ->Arg(1)
      ->Arg(2)
      ->ArgName("threads")
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->MeasureProcessCPUTime();
  benchmark::RegisterBenchmark(("SingleSourceSolve/" + name).c_str(),
                               BM_SingleSourceSolve, mesh)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("FarthestPointSampling512/" + name).c_str(),
                               BM_FarthestPointSampling, mesh)
      ->Unit(benchmark::kMillisecond);
}

}  // namespace
}  // namespace cmaps

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  static const cmaps::TriangleMesh sphere = cmaps::test::DeformedSphere(22);
  cmaps::Register("deformed_sphere_4842", &sphere);
  static cmaps::TriangleMesh faust;
  const std::filesystem::path path =
      std::filesystem::path(CMAPS_SHARED_DATA_DIR) / "faust5k" / "tr_reg_000.off";
  if (std::filesystem::exists(path)) {
    absl::StatusOr<cmaps::TriangleMesh> loaded = cmaps::LoadMesh(path);
    if (loaded.ok()) {
      faust = *std::move(loaded);
      cmaps::Register("faust5k_tr_reg_000", &faust);
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
