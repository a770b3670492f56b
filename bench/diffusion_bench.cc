// diffusion_bench: end-to-end driver for the soft maps of Sec. 3 (eqs 1-2) on a
// benchmark folder. It makes initial maps from the ground truth with seeded corruption
// (cmaps/maps/synthetic_initial_maps.h), passes them through the CSV format, builds
// M_init, diffuses from one base shape with the three strategies of the paper's Fig. 5
// and prints, per strategy, the ground-truth error of the argmax of every soft map
// (the "best soft correspondence" of Fig. 5, left), the entries per row (Fig. 5,
// right) and the time. Errors follow ../shared/data/README.md: a template point is
// snapped to its source sample, its image is the sample vertex of the row's argmax,
// the error is the geodesic distance to the true vertex over sqrt(area).
//
//   diffusion_bench [--collection DIR] [--shapes N] [--samples M] [--pairs knn:K|all]
//       [--wrong F] [--patch R] [--jitter F] [--flip F] [--seed S] [--base B]
//       [--variants none,after,throughout] [--iterations I] [--row-cap R]
//       [--active A] [--exponent P]
// Defaults: faust5k, 10 shapes (every tenth), M = 256, knn:4, 30% wrong in patches of
// 4 rings, base 0, all three strategies. Exits 0 with a message when the data is absent.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/eval/map_evaluation.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/maps/synthetic_initial_maps.h"
#include "cmaps/mesh/mesh_io.h"
#include "cmaps/shape/geodesic_distance.h"
#include "cmaps/shape/shape.h"
#include "cmaps/sync/diffusion.h"
#include "synthetic_maps_flags.h"

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

struct Figures {
  double sum = 0.0;
  int64_t count = 0, under5 = 0, under10 = 0, under25 = 0, unmapped = 0;
  void Add(const std::vector<double>& errors) {
    for (const double e : errors) {
      if (!std::isfinite(e)) {
        ++unmapped;
        continue;
      }
      sum += e;
      ++count;
      under5 += e <= 0.05;
      under10 += e <= 0.10;
      under25 += e <= 0.25;
    }
  }
  std::string Report() const {
    const double n = std::max<int64_t>(count, 1);
    char line[200];
    std::snprintf(line, sizeof(line),
                  "mean %.4f, <=0.05 %.3f, <=0.10 %.3f, <=0.25 %.3f, unmapped %lld",
                  sum / n, under5 / n, under10 / n, under25 / n,
                  static_cast<long long>(unmapped));
    return line;
  }
};

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "diffusion_bench: %s\n", status.ToString().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path collection =
      std::filesystem::path(CMAPS_SHARED_DATA_DIR) / "faust5k";
  int num_shapes = 10, samples = 256, base = 0, iterations = -1, row_cap = -1;
  double active_threshold = -1.0, exponent = -1.0;
  cmaps::SyntheticMapsOptions synthetic;
  synthetic.pairs.degree = 4;
  synthetic.corruption.wrong_fraction = 0.3;
  synthetic.corruption.wrong_patch_rings = 4;
  std::vector<std::string> variants = {"none", "after", "throughout"};
  constexpr char kProgram[] = "diffusion_bench";
  constexpr int kMaxInt = std::numeric_limits<int>::max();
  const std::optional<cmaps::cli::ParsedFlags> flags = cmaps::bench::ParseBenchFlags(
      kProgram, argc, argv,
      cmaps::bench::WithFlags({{"collection", true},
                               {"shapes", true},
                               {"samples", true},
                               {"base", true},
                               {"iterations", true},
                               {"row-cap", true},
                               {"exponent", true},
                               {"active", true},
                               {"variants", true}},
                              cmaps::bench::SyntheticMapsFlagSpecs()));
  if (!flags) return 2;
  if (flags->Has("collection")) collection = *flags->Get("collection");
  if (const std::optional<std::string> list = flags->Get("variants")) {
    variants = absl::StrSplit(*list, ',');
  }
  // -1 (the defaults of the four overrides) keeps the library's option.
  const bool ok =
      cmaps::bench::ReadSyntheticMapsFlags(kProgram, *flags, synthetic) &&
      cmaps::bench::ReadInt(kProgram, *flags, "shapes", 2, kMaxInt, &num_shapes) &&
      cmaps::bench::ReadInt(kProgram, *flags, "samples", 1, kMaxInt, &samples) &&
      cmaps::bench::ReadInt(kProgram, *flags, "base", 0, kMaxInt, &base) &&
      cmaps::bench::ReadInt(kProgram, *flags, "iterations", -1, kMaxInt, &iterations) &&
      cmaps::bench::ReadInt(kProgram, *flags, "row-cap", -1, kMaxInt, &row_cap) &&
      cmaps::bench::ReadDouble(kProgram, *flags, "exponent", -1.0, 1e6, &exponent) &&
      cmaps::bench::ReadDouble(kProgram, *flags, "active", -1.0, 1e6, &active_threshold);
  if (!ok) return 2;
  std::error_code error;
  if (!std::filesystem::is_directory(collection, error)) {
    std::printf("diffusion_bench: %s is absent, nothing to measure\n",
                collection.string().c_str());
    return 0;
  }

  // Every (count / num_shapes)-th mesh of the folder, in name order.
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(collection, error)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".off" || ext == ".ply" || ext == ".obj") {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  if (static_cast<int>(names.size()) < num_shapes) {
    return Fail(absl::InvalidArgumentError("fewer meshes than --shapes"));
  }
  for (int i = 0; i < num_shapes; ++i) {
    synthetic.shapes.push_back(names[i * (names.size() / num_shapes)]);
  }

  Clock::time_point start = Clock::now();
  absl::StatusOr<cmaps::SyntheticMaps> initial =
      cmaps::MakeSyntheticInitialMaps(collection, synthetic);
  if (!initial.ok()) return Fail(initial.status());
  std::printf("initial maps: %s (%.2f s)\n", initial->summary.BriefReport().c_str(),
              Seconds(start));

  start = Clock::now();
  std::vector<cmaps::Shape> shapes(num_shapes);
  std::vector<cmaps::ShapeGroundTruth> truth(num_shapes);
  std::vector<absl::Status> errors(num_shapes);
  for (int i = 0; i < num_shapes; ++i) {
    const std::string& name = synthetic.shapes[i];
    absl::StatusOr<cmaps::TriangleMesh> mesh = [&]() {
      for (const char* ext : {".off", ".ply", ".obj"}) {
        if (std::filesystem::exists(collection / (name + ext))) {
          return cmaps::LoadMesh(collection / (name + ext));
        }
      }
      return absl::StatusOr<cmaps::TriangleMesh>(absl::NotFoundError(name));
    }();
    if (!mesh.ok()) return Fail(mesh.status());
    cmaps::PreprocessOptions preprocess;
    preprocess.num_samples = samples;
    absl::StatusOr<cmaps::Shape> shape = cmaps::PreprocessShape(*mesh, preprocess);
    if (!shape.ok()) return Fail(shape.status());
    absl::StatusOr<cmaps::ShapeGroundTruth> gt =
        cmaps::ReadTemplateGroundTruth(collection, name, shape->mesh.num_vertices());
    truth[i] = gt.ok() ? *gt : cmaps::IdentityGroundTruth(shape->mesh.num_vertices());
    shapes[i] = *std::move(shape);
  }
  std::printf("preprocessing: %d shapes x %d samples (%.2f s), sigma %.4f\n", num_shapes,
              samples, Seconds(start), cmaps::CollectionSigma(shapes));

  start = Clock::now();
  std::stringstream csv;
  if (absl::Status s =
          cmaps::WriteInitialMapsCsv(initial->maps, initial->shape_names, csv);
      !s.ok()) {
    return Fail(s);
  }
  cmaps::InitialMapCsvSummary csv_summary;
  absl::StatusOr<std::vector<cmaps::InitialMap>> maps =
      cmaps::ParseInitialMapsCsv(csv, shapes, {}, &csv_summary);
  if (!maps.ok()) return Fail(maps.status());
  cmaps::ModelGraph graph(num_shapes);
  std::vector<int> counts;
  for (const cmaps::Shape& s : shapes) counts.push_back(s.num_samples());
  for (cmaps::InitialMap& map : *maps) {
    if (absl::Status s = graph.AddMap(std::move(map), counts); !s.ok()) return Fail(s);
  }
  std::printf(
      "CSV round trip: %lld rows, %lld outvoted, %lld samples mapped (%.2f s); G %.2f\n",
      static_cast<long long>(csv_summary.snap.rows),
      static_cast<long long>(csv_summary.snap.outvoted_rows),
      static_cast<long long>(csv_summary.snap.mapped_samples), Seconds(start),
      graph.AverageValence());

  std::vector<cmaps::DiffusionResult> results;
  for (const std::string& variant : variants) {
    cmaps::DiffusionOptions options;
    options.sharpen_during = variant == "throughout";
    options.sharpen_after = variant != "none";
    if (iterations >= 0) options.sharpening.max_iterations = iterations;
    if (row_cap >= 0) options.max_row_nonzeros = row_cap;
    if (exponent >= 0) options.sharpening.climb_exponent = exponent;
    if (active_threshold >= 0) options.sharpening.active_threshold = active_threshold;
    absl::StatusOr<cmaps::DiffusionResult> result =
        cmaps::DiffuseFromBase(graph, shapes, base, options);
    if (!result.ok()) return Fail(result.status());
    std::printf("%-10s %s\n", variant.c_str(), result->FullReport().c_str());
    results.push_back(*std::move(result));
  }

  // Ground-truth errors: per target, geodesics from its sample vertices once.
  std::vector<Figures> figures(variants.size()), direct(1);
  for (int i = 0; i < num_shapes; ++i) {
    if (i == base) continue;
    const cmaps::Shape& target = shapes[i];
    absl::StatusOr<cmaps::GeodesicDistance> geodesic =
        cmaps::GeodesicDistance::Create(target.mesh);
    if (!geodesic.ok()) return Fail(geodesic.status());
    const int m = target.num_samples();
    std::vector<Eigen::VectorXd> from_sample(m);
#pragma omp parallel for schedule(dynamic)
    for (int t = 0; t < m; ++t) {
      const int v = target.samples[t];
      from_sample[t] = geodesic->DistancesFrom(std::span<const int>(&v, 1));
    }
    auto evaluate =
        [&](const cmaps::PointMap& sample_map) -> absl::StatusOr<cmaps::MapErrors> {
      absl::StatusOr<std::vector<int>> vertex_map = cmaps::SampleMapToVertexMap(
          shapes[base].vertex_to_sample, sample_map, target.samples);
      if (!vertex_map.ok()) return vertex_map.status();
      return cmaps::EvaluateVertexMap(
          *vertex_map, truth[base], truth[i], target.mesh.num_vertices(), target.scale,
          [&](int v) {
            const auto it = std::find(target.samples.begin(), target.samples.end(), v);
            return from_sample[it - target.samples.begin()];
          });
    };
    if (const cmaps::InitialMap* map = graph.Find(base, i)) {
      absl::StatusOr<cmaps::MapErrors> e = evaluate(map->map);
      if (!e.ok()) return Fail(e.status());
      direct[0].Add(e->errors);
    }
    for (size_t v = 0; v < variants.size(); ++v) {
      const cmaps::SoftMap& c = results[v].soft_maps[i];
      cmaps::PointMap argmax(c.rows(), cmaps::kUnmapped);
      for (int s = 0; s < c.rows(); ++s) {
        double best = -1.0;
        for (cmaps::SoftMap::InnerIterator it(c, s); it; ++it) {
          if (it.value() > best) {
            best = it.value();
            argmax[s] = static_cast<int>(it.col());
          }
        }
      }
      absl::StatusOr<cmaps::MapErrors> e = evaluate(argmax);
      if (!e.ok()) return Fail(e.status());
      figures[v].Add(e->errors);
    }
  }
  std::printf("\nground-truth error from base %d (%s)\n", base,
              synthetic.shapes[base].c_str());
  std::printf("  %-12s %s (direct maps from the base only)\n", "initial",
              direct[0].Report().c_str());
  for (size_t v = 0; v < variants.size(); ++v) {
    std::printf("  %-12s %s; %.2f entries/row, %.2f s\n", variants[v].c_str(),
                figures[v].Report().c_str(), results[v].mean_row_nonzeros,
                results[v].seconds);
  }
  return 0;
}
