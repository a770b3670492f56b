// Driver for the built-in initial maps (core/include/cmaps/initial/): time of the whole
// stage on 2 cores and ground-truth errors of the maps, per ../shared/data/README.md
// (a sample map is evaluated on vertices by snapping each source vertex to its nearest
// sample; images are target samples). Prints figures; asserts nothing.
//
//   initial_maps_bench [faust5k|tosca5k|DIR] [count] [stride] [num_samples]
// faust5k: tr_reg_000, 005, ... (count shapes, every stride-th). tosca5k: classes cat,
// dog, horse, michael (count shapes per class at most). DIR: every .off mesh of a folder
// with corres/ ground truth (e.g. the default collection written by `cmaps demo`).
// Prints which maps are flipped (closer to the mirrored ground truth), source by
// target. Skips cleanly without data.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "cmaps/eval/error_summary.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/eval/map_evaluation.h"
#include "cmaps/initial/initial_maps.h"
#include "cmaps/initial/map_orientation.h"
#include "cmaps/maps/map_cycle_scores.h"
#include "cmaps/mesh/mesh_io.h"
#include "cmaps/shape/geodesic_distance.h"
#include "cmaps/shape/shape.h"

namespace cmaps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// One shape with what evaluation needs: geodesic distances from every sample to every
// vertex (so that a map whose images are samples costs no further solves).
struct BenchShape {
  Shape shape;
  ShapeGroundTruth truth;
  Eigen::MatrixXf sample_to_vertex;  // M by #V, file units
  SampleFrames frames;               // for the orientation score of the maps
};

// PreprocessShape (geodesic farthest-point samples, distances, Voronoi cells), plus the
// M x #V table of geodesic distances from the samples for the evaluation.
absl::StatusOr<BenchShape> Prepare(TriangleMesh mesh, int num_samples) {
  BenchShape out;
  PreprocessOptions options;
  options.num_samples = num_samples;
  auto shape = PreprocessShape(std::move(mesh), options);
  if (!shape.ok()) return shape.status();
  out.shape = *std::move(shape);
  auto laplacian = BuildCotanLaplacian(out.shape.mesh);
  if (!laplacian.ok()) return laplacian.status();
  out.frames = ComputeSampleFrames(out.shape, *laplacian);
  auto geodesics = GeodesicDistance::Create(out.shape.mesh);
  if (!geodesics.ok()) return geodesics.status();
  const int m = out.shape.num_samples();
  out.sample_to_vertex.resize(m, out.shape.mesh.num_vertices());
#pragma omp parallel for schedule(dynamic, 8) num_threads(2)
  for (int s = 0; s < m; ++s) {
    const int src = out.shape.samples[s];
    const Eigen::VectorXd d = geodesics->DistancesFrom(std::span<const int>(&src, 1));
    out.sample_to_vertex.row(s) = d.cast<float>().transpose();
  }
  return out;
}

// Quartiles and the fraction below zero (an orientation-reversing map).
void PrintScores(const char* label, std::vector<double> scores) {
  if (scores.empty()) {
    std::printf("%s none\n", label);
    return;
  }
  std::sort(scores.begin(), scores.end());
  const auto at = [&](double q) {
    return scores[static_cast<size_t>(q * (scores.size() - 1))];
  };
  const auto negative =
      std::count_if(scores.begin(), scores.end(), [](double x) { return x < 0; });
  std::printf(
      "%s min %.3f, q1 %.3f, median %.3f, q3 %.3f, max %.3f; %td of %zu below 0\n", label,
      scores.front(), at(0.25), at(0.5), at(0.75), scores.back(), negative,
      scores.size());
}

int Run(const std::string& dataset, int count, int stride, int num_samples) {
  const bool folder = dataset != "faust5k" && dataset != "tosca5k";
  const fs::path root =
      folder ? fs::path(dataset) : fs::path(CMAPS_SHARED_DATA_DIR) / dataset;
  if (!fs::exists(root)) {
    std::printf("SKIP: %s not found (../shared/data is absent)\n", root.c_str());
    return 0;
  }
  std::vector<std::vector<std::string>> collections;
  if (folder) {  // every .off mesh of the folder (with corres/ ground truth)
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(root)) {
      if (entry.path().extension() == ".off")
        names.push_back(entry.path().stem().string());
    }
    std::sort(names.begin(), names.end());
    collections.push_back(names);
  } else if (dataset == "faust5k") {
    std::vector<std::string> names;
    for (int i = 0; i < count; ++i)
      names.push_back(absl::StrFormat("tr_reg_%03d", i * stride));
    collections.push_back(names);
  } else {
    for (const char* cls : {"cat", "dog", "horse", "michael"}) {
      std::vector<std::string> names;
      for (int i = 0; i < count; ++i) {
        const std::string name = absl::StrFormat("%s%d", cls, i * stride);
        if (fs::exists(root / (name + ".off"))) names.push_back(name);
      }
      collections.push_back(names);
    }
  }
  ErrorAccumulator all_plain, all_sym;
  for (const auto& names : collections) {
    const auto t_prep = Clock::now();
    std::vector<BenchShape> bench(names.size());
    for (size_t i = 0; i < names.size(); ++i) {
      auto mesh = LoadMesh(root / (names[i] + ".off"));
      if (!mesh.ok()) {
        std::printf("cannot load %s: %s\n", names[i].c_str(),
                    mesh.status().ToString().c_str());
        return 1;
      }
      const int nv = mesh->num_vertices();
      auto prepared = Prepare(*std::move(mesh), num_samples);
      auto truth = ReadTemplateGroundTruth(root, names[i], nv);
      if (!prepared.ok() || !truth.ok()) {
        std::printf("cannot prepare %s\n", names[i].c_str());
        return 1;
      }
      bench[i] = *std::move(prepared);
      bench[i].truth = *std::move(truth);
    }
    std::vector<Shape> shapes;
    for (auto& b : bench) shapes.push_back(b.shape);
    std::printf("%s: %zu shapes (%s ... %s), %d samples, preprocessing %.1f s\n",
                dataset.c_str(), names.size(), names.front().c_str(),
                names.back().c_str(), num_samples, Since(t_prep));

    InitialMapOptions options;
    InitialMapSummary summary;
    const auto t0 = Clock::now();
    auto graph = ComputeInitialMaps(shapes, options, nullptr, &summary);
    const double seconds = Since(t0);
    if (!graph.ok()) {
      std::printf("ComputeInitialMaps failed: %s\n", graph.status().ToString().c_str());
      return 1;
    }
    std::printf("%s\nwall time of ComputeInitialMaps: %.1f s (%.3f s per map)\n",
                summary.BriefReport().c_str(), seconds, seconds / summary.num_maps);

    ErrorAccumulator plain, sym;
    int flipped = 0;
    // Orientation score (map_orientation.h) and cycle score (map_cycle_scores.h, in
    // units of sigma) of the flipped and of the other maps.
    std::vector<double> scores[2], cycle_scores[2];
    const std::vector<MapCycleScore> cycles = MapCycleScores(*graph, shapes);
    const double sigma = CollectionSigma(shapes);
    size_t map_index = 0;
    std::vector<std::string> flip_rows(bench.size(), std::string(bench.size(), '.'));
    for (const InitialMap& map : graph->maps()) {
      const BenchShape& s = bench[map.source];
      const BenchShape& t = bench[map.target];
      auto vertex_map =
          SampleMapToVertexMap(s.shape.vertex_to_sample, map.map, t.shape.samples);
      if (!vertex_map.ok()) return 1;
      // Images are target samples: look their rows up.
      std::vector<int> sample_of(t.shape.mesh.num_vertices(), -1);
      for (int k = 0; k < t.shape.num_samples(); ++k) sample_of[t.shape.samples[k]] = k;
      TargetDistanceFn distances = [&](int v) -> Eigen::VectorXd {
        return t.sample_to_vertex.row(sample_of[v]).transpose().cast<double>();
      };
      auto errors =
          EvaluateVertexMap(*vertex_map, s.truth, t.truth, t.shape.mesh.num_vertices(),
                            t.shape.scale, distances);
      if (!errors.ok()) {
        std::printf("evaluation failed: %s\n", errors.status().ToString().c_str());
        return 1;
      }
      plain.Add(errors->errors);
      sym.Add(errors->symmetric_errors);
      const double score = MapOrientation(s.frames, t.frames, map.map).score;
      bool is_flipped = false;
      // Flipped: closer to the mirrored ground truth than to the true one.
      ShapeGroundTruth mirrored = t.truth;
      if (mirrored.template_to_vertex_mirrored) {
        mirrored.template_to_vertex = *mirrored.template_to_vertex_mirrored;
        auto mirror_errors =
            EvaluateVertexMap(*vertex_map, s.truth, mirrored, t.shape.mesh.num_vertices(),
                              t.shape.scale, distances);
        if (mirror_errors.ok() && SummarizeErrors(mirror_errors->errors).mean <
                                      SummarizeErrors(errors->errors).mean) {
          ++flipped;
          flip_rows[map.source][map.target] = 'F';
          is_flipped = true;
        }
      }
      scores[is_flipped].push_back(score);
      cycle_scores[is_flipped].push_back(cycles[map_index++].score / sigma);
    }
    std::printf("plain:     %s\n", plain.Summary().BriefReport().c_str());
    std::printf("sym-tol.:  %s\n", sym.Summary().BriefReport().c_str());
    std::printf("flipped maps: %d of %zu (%.1f%%)\n", flipped, graph->maps().size(),
                100.0 * flipped / std::max<size_t>(1, graph->maps().size()));
    PrintScores("orientation score, flipped maps:", scores[1]);
    PrintScores("orientation score, other maps:  ", scores[0]);
    PrintScores("cycle score / sigma, flipped:   ", cycle_scores[1]);
    PrintScores("cycle score / sigma, others:    ", cycle_scores[0]);
    // Row = source, column = target; F: the map is closer to the mirrored truth.
    for (size_t i = 0; i < bench.size(); ++i) {
      std::printf("  %-12s %s\n", names[i].c_str(), flip_rows[i].c_str());
    }
    std::printf("\n");
    all_plain.Merge(plain);
    all_sym.Merge(sym);
  }
  if (collections.size() > 1) {
    std::printf("all classes plain:    %s\n", all_plain.Summary().BriefReport().c_str());
    std::printf("all classes sym-tol.: %s\n", all_sym.Summary().BriefReport().c_str());
  }
  return 0;
}

}  // namespace
}  // namespace cmaps

int main(int argc, char** argv) {
  // Positional arguments (no flags): [dataset] [count] [stride] [samples].
  const std::string dataset = argc > 1 ? argv[1] : "faust5k";
  int numbers[3] = {20, 5, 512};  // count, stride, samples
  bool ok = argc <= 5;
  for (int a = 2; ok && a < argc; ++a) {
    ok = absl::SimpleAtoi(argv[a], &numbers[a - 2]) && numbers[a - 2] >= 1;
  }
  if (!ok || (dataset != "faust5k" && dataset != "tosca5k" &&
              !std::filesystem::is_directory(dataset))) {
    std::printf(
        "usage: initial_maps_bench [faust5k|tosca5k|DIR] [count] [stride] [samples]\n");
    return 2;
  }
  return cmaps::Run(dataset, numbers[0], numbers[1], numbers[2]);
}
