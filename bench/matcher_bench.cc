// matcher_bench: the CPU cost of one built-in initial map (initial/pairwise_matcher.h)
// once both shapes' spectra are computed, part by part, on one thread: the initial
// functional-map fit, and the whole match (fit, ZoomOut, read-off at the samples,
// distortion). Every ordered pair of the shapes is matched; medians are printed.
//
//   matcher_bench [--collection DIR] [--shapes N] [--vertices V] [--reference 0|1]
//
// Shapes: the first N meshes (name order) of DIR (default ../shared/data/faust5k,
// N = 4); with `--collection none` (any path that is no folder), N figures of the
// generated default collection at V vertices (default 5000). `--reference 1` also runs
// the double-precision reference chain (FitFunctionalMap, functional_map.h's ZoomOut and
// PointMapFromFunctionalMap at the samples, snapped as the matcher snaps) and prints
// its time and how many sample images equal the matcher's.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bench_flags.h"
#include "cmaps/collection/default_collection.h"
#include "cmaps/initial/functional_map.h"
#include "cmaps/initial/pairwise_matcher.h"
#include "cmaps/mesh/mesh_io.h"

namespace {

// CPU seconds of the calling thread: what a call costs on an idle core.
double ThreadCpu() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "matcher_bench: %s\n", status.ToString().c_str());
  return 1;
}

// The double-precision chain the matcher's single start computes (see the header).
cmaps::PointMap ReferenceMap(const cmaps::Shape& source, const cmaps::ShapeSpectrum& ss,
                             const cmaps::Shape& target, const cmaps::ShapeSpectrum& ts,
                             const cmaps::MatcherOptions& options) {
  const Eigen::MatrixXd initial =
      *cmaps::FitFunctionalMap(ss, ts, options.functional_map);
  const Eigen::MatrixXd p = *cmaps::ZoomOut(ss, ts, initial, options.zoomout);
  std::vector<int> queries, rows, all_target(ts.laplacian.num_vertices());
  for (int i = 0; i < source.num_samples(); ++i) {
    if (ss.sample_local[i] >= 0) {
      queries.push_back(ss.sample_local[i]);
      rows.push_back(i);
    }
  }
  for (size_t c = 0; c < all_target.size(); ++c) all_target[c] = static_cast<int>(c);
  const std::vector<int> images =
      cmaps::PointMapFromFunctionalMap(ss, ts, p, queries, all_target);
  cmaps::PointMap map(source.num_samples(), cmaps::kUnmapped);
  for (size_t r = 0; r < rows.size(); ++r) {
    const int v = ts.laplacian.component_vertices[images[r]];
    if (v < static_cast<int>(target.vertex_to_sample.size())) {
      map[rows[r]] = target.vertex_to_sample[v];
    }
  }
  return map;
}

absl::StatusOr<std::vector<cmaps::TriangleMesh>> LoadShapes(
    const std::filesystem::path& dir, int count, int vertices) {
  std::vector<cmaps::TriangleMesh> out;
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) {
    cmaps::DefaultCollectionOptions options;
    options.num_shapes = std::max(8, count);
    options.min_vertices = options.max_vertices = vertices;
    absl::StatusOr<cmaps::GeneratedCollection> g =
        cmaps::GenerateDefaultCollection(options);
    if (!g.ok()) return g.status();
    for (int s = 0; s < count; ++s) out.push_back(std::move(g->meshes[s]));
    return out;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".off") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (static_cast<int>(files.size()) > count) files.resize(count);
  for (const auto& file : files) {
    absl::StatusOr<cmaps::TriangleMesh> mesh = cmaps::LoadMesh(file);
    if (!mesh.ok()) return mesh.status();
    out.push_back(*std::move(mesh));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path dir = std::filesystem::path(CMAPS_SHARED_DATA_DIR) / "faust5k";
  int num_shapes = 4, vertices = 5000, reference = 0;
  constexpr char kProgram[] = "matcher_bench";
  const std::optional<cmaps::cli::ParsedFlags> flags = cmaps::bench::ParseBenchFlags(
      kProgram, argc, argv,
      {{"collection", true}, {"shapes", true}, {"vertices", true}, {"reference", true}});
  if (!flags) return 2;
  if (flags->Has("collection")) dir = *flags->Get("collection");
  if (!cmaps::bench::ReadInt(kProgram, *flags, "shapes", 2, 1000, &num_shapes) ||
      !cmaps::bench::ReadInt(kProgram, *flags, "vertices", 500, 200000, &vertices) ||
      !cmaps::bench::ReadInt(kProgram, *flags, "reference", 0, 1, &reference)) {
    return 2;
  }
  absl::StatusOr<std::vector<cmaps::TriangleMesh>> meshes =
      LoadShapes(dir, num_shapes, vertices);
  if (!meshes.ok()) return Fail(meshes.status());
  std::vector<cmaps::Shape> shapes;
  std::vector<cmaps::ShapeSpectrum> spectra;
  for (cmaps::TriangleMesh& mesh : *meshes) {
    absl::StatusOr<cmaps::Shape> shape = cmaps::PreprocessShape(std::move(mesh), {});
    if (!shape.ok()) return Fail(shape.status());
    absl::StatusOr<cmaps::ShapeSpectrum> spectrum = cmaps::ComputeShapeSpectrum(*shape);
    if (!spectrum.ok()) return Fail(spectrum.status());
    shapes.push_back(*std::move(shape));
    spectra.push_back(*std::move(spectrum));
  }
  std::printf("%zu shapes (%s), %d vertices for the first\n", shapes.size(),
              dir.string().c_str(), shapes[0].mesh.num_vertices());
  const cmaps::MatcherOptions options;
  std::vector<double> fit, match, ref;
  int64_t equal = 0, compared = 0;
  for (size_t i = 0; i < shapes.size(); ++i) {
    for (size_t j = 0; j < shapes.size(); ++j) {
      if (i == j) continue;
      double start = ThreadCpu();
      if (!cmaps::FitFunctionalMap(spectra[i], spectra[j], options.functional_map).ok())
        return 1;
      fit.push_back(ThreadCpu() - start);
      start = ThreadCpu();
      absl::StatusOr<cmaps::PairwiseMatch> m =
          cmaps::MatchShapes(shapes[i], spectra[i], shapes[j], spectra[j], options);
      if (!m.ok()) return Fail(m.status());
      match.push_back(ThreadCpu() - start);
      if (reference == 0) continue;
      start = ThreadCpu();
      const cmaps::PointMap r =
          ReferenceMap(shapes[i], spectra[i], shapes[j], spectra[j], options);
      ref.push_back(ThreadCpu() - start);
      for (size_t s = 0; s < r.size(); ++s) {
        equal += r[s] == m->map[s];
        ++compared;
      }
    }
  }
  std::printf("%zu ordered pairs, CPU median per pair, 1 thread:\n", fit.size());
  std::printf("  initial fit (FitFunctionalMap)   %.4f s\n", Median(fit));
  std::printf("  whole match (MatchShapes)        %.4f s\n", Median(match));
  if (reference == 1) {
    std::printf("  double-precision reference chain %.4f s; sample images equal %.2f%%\n",
                Median(ref), 100.0 * equal / std::max<int64_t>(1, compared));
  }
  return 0;
}
