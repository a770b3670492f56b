// dense_maps_bench: the cost of dense vertex maps (pipeline/dense_maps.h) once the
// per-shape data is in the snapshot: the first request of one pair from a freshly
// loaded snapshot, then every ordered pair one after the other, on 1 thread and on
// `--threads` (the nearest-neighbour searches split), and the snapshot's size.
//
//   dense_maps_bench [--collection DIR] [--shapes N] [--threads T] [--reference 0|1]
//                    [--step S] [--points P] [--vertices V] [--brute 0|1]
//
// Shapes: the first N meshes (name order) of DIR (default ../shared/data/faust5k,
// N = 4); with `--collection none` (any path that is no folder), N figures of the
// generated default collection at V vertices (default 5000; 12500 for the issue's
// SCAPE-sized figure). The collection is built with the default options (the matcher
// makes M_init).
// `--reference 1` also runs the method as it was before the per-shape data (double
// precision spectra, functional_map.h's ZoomOut and nearest neighbours; the spectra
// computed once beforehand) and prints its time and how many images agree.
// `--brute 1` (default) also runs every pair with the brute-force final search
// (DenseMapOptions::pruned_search = false), each right after the same pair with the
// pruned search (both timed), and prints how many images agree.
// `--step` and `--points` change the ZoomOut step and the number of ZoomOut points, for
// experiments (the data are recomputed for --points).
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "bench_flags.h"
#include "cmaps/collection/default_collection.h"
#include "cmaps/initial/functional_map.h"
#include "cmaps/mesh/off_writer.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/dense_data_codec.h"
#include "cmaps/pipeline/dense_maps.h"
#include "cmaps/store/snapshot_file.h"

namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU seconds of the process (all threads): on a loaded machine the single-thread
// figures are read from this, which is what the call costs on an idle core.
double CpuNow() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "dense_maps_bench: %s\n", status.ToString().c_str());
  return 1;
}

// The method before per-shape data: double spectra, functional_map.h's ZoomOut and
// nearest neighbours; local images of the source's component vertices.
std::vector<int> ReferenceImages(const cmaps::Shape& source,
                                 const cmaps::ShapeSpectrum& ss,
                                 const cmaps::Shape& target,
                                 const cmaps::ShapeSpectrum& ts,
                                 const cmaps::PointMap& phi,
                                 const cmaps::DenseMapOptions& options) {
  std::vector<int> from, to;
  for (int s = 0; s < source.num_samples(); ++s) {
    if (phi[s] < 0) continue;
    const int a = ss.sample_local[s], b = ts.sample_local[phi[s]];
    if (a >= 0 && b >= 0) {
      from.push_back(a);
      to.push_back(b);
    }
  }
  const int k =
      std::max(2, std::min({options.initial_size, static_cast<int>(from.size()) / 2,
                            ss.basis.size(), ts.basis.size()}));
  const Eigen::MatrixXd initial = cmaps::FitFromCorrespondences(ss, ts, k, from, to);
  const Eigen::MatrixXd p = *cmaps::ZoomOut(ss, ts, initial, options.zoomout);
  std::vector<int> all_source(ss.laplacian.num_vertices()),
      all_target(ts.laplacian.num_vertices());
  for (size_t c = 0; c < all_source.size(); ++c) all_source[c] = static_cast<int>(c);
  for (size_t c = 0; c < all_target.size(); ++c) all_target[c] = static_cast<int>(c);
  return cmaps::PointMapFromFunctionalMap(ss, ts, p, all_source, all_target);
}

struct Times {
  std::vector<double> seconds, cpu;
  void Add(Clock::time_point start, double cpu_start) {
    seconds.push_back(Since(start));
    cpu.push_back(CpuNow() - cpu_start);
  }
  void Print(const char* what) {
    const auto stats = [](std::vector<double> v, double* mean, double* median) {
      std::sort(v.begin(), v.end());
      double sum = 0.0;
      for (const double s : v) sum += s;
      *mean = sum / v.size();
      *median = v[v.size() / 2];
    };
    double wall_mean, wall_median, cpu_mean, cpu_median;
    stats(seconds, &wall_mean, &wall_median);
    stats(cpu, &cpu_mean, &cpu_median);
    std::printf(
        "%-28s %3zu pairs: wall mean %.4f s, median %.4f s; cpu mean %.4f s, median "
        "%.4f s\n",
        what, seconds.size(), wall_mean, wall_median, cpu_mean, cpu_median);
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path collection_dir =
      std::filesystem::path(CMAPS_SHARED_DATA_DIR) / "faust5k";
  bool generated = false;
  int num_shapes = 4, threads = 2, points = 0;
  bool reference = false;
  cmaps::DenseMapOptions dense;
  constexpr char kProgram[] = "dense_maps_bench";
  constexpr int kMaxInt = std::numeric_limits<int>::max();
  const std::optional<cmaps::cli::ParsedFlags> flags =
      cmaps::bench::ParseBenchFlags(kProgram, argc, argv,
                                    {{"collection", true},
                                     {"shapes", true},
                                     {"threads", true},
                                     {"reference", true},
                                     {"step", true},
                                     {"points", true},
                                     {"vertices", true},
                                     {"brute", true}});
  if (!flags) return 2;
  if (flags->Has("collection")) collection_dir = *flags->Get("collection");
  int reference_flag = 0, generated_vertices = 5000, brute_flag = 1;
  const bool ok =
      cmaps::bench::ReadInt(kProgram, *flags, "shapes", 2, kMaxInt, &num_shapes) &&
      cmaps::bench::ReadInt(kProgram, *flags, "threads", 1, kMaxInt, &threads) &&
      cmaps::bench::ReadInt(kProgram, *flags, "reference", 0, 1, &reference_flag) &&
      cmaps::bench::ReadInt(kProgram, *flags, "brute", 0, 1, &brute_flag) &&
      cmaps::bench::ReadInt(kProgram, *flags, "step", 1, kMaxInt, &dense.zoomout.step) &&
      cmaps::bench::ReadInt(kProgram, *flags, "points", 1, kMaxInt, &points) &&
      cmaps::bench::ReadInt(kProgram, *flags, "vertices", 500, 200000,
                            &generated_vertices);
  if (!ok) return 2;
  reference = reference_flag == 1;
  const bool brute = brute_flag == 1;
  std::error_code error;
  const std::filesystem::path work = std::filesystem::temp_directory_path() /
                                     ("dense_maps_bench." + std::to_string(getpid()));
  std::filesystem::create_directories(work, error);
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(collection_dir, error)) {
    for (const auto& entry : std::filesystem::directory_iterator(collection_dir)) {
      if (entry.path().extension() == ".off" || entry.path().extension() == ".ply") {
        files.push_back(entry.path());
      }
    }
    std::sort(files.begin(), files.end());
    if (static_cast<int>(files.size()) > num_shapes) files.resize(num_shapes);
  } else {
    generated = true;
    cmaps::DefaultCollectionOptions options;
    options.num_shapes = std::max(8, num_shapes);
    options.min_vertices = options.max_vertices = generated_vertices;
    const absl::StatusOr<cmaps::GeneratedCollection> g =
        cmaps::GenerateDefaultCollection(options);
    if (!g.ok()) return Fail(g.status());
    for (int s = 0; s < num_shapes; ++s) {
      files.push_back(work / (g->meshes[s].name + ".off"));
      if (absl::Status st = cmaps::WriteOff(g->meshes[s], files.back()); !st.ok())
        return Fail(st);
    }
  }
  std::printf("collection: %s, %zu shapes\n",
              generated ? absl::StrCat("generated (default collection, ",
                                       generated_vertices, " vertices)")
                              .c_str()
                        : collection_dir.string().c_str(),
              files.size());

  // Build (the matcher makes M_init; its spectra give the dense-map data).
  cmaps::NullProgress progress;
  cmaps::BuildSummary summary;
  Clock::time_point start = Clock::now();
  absl::StatusOr<cmaps::BuiltCollection> built =
      cmaps::BuildCollection(files, cmaps::BuildOptions{}, progress, &summary);
  if (!built.ok()) return Fail(built.status());
  std::printf("build %.1f s: %s\n", Since(start), summary.BriefReport().c_str());
  if (points > 0) {
    cmaps::DenseMapsOptions options;
    options.spectrum.num_points = points;
    built->dense_data.reset();
    if (absl::Status st = cmaps::AddDenseData(*built, options, progress); !st.ok())
      return Fail(st);
  }

  // Snapshot round trip, then the first request from the loaded collection.
  const std::filesystem::path snapshot_path = work / "collection.cmaps";
  if (absl::Status st = cmaps::ToSnapshot(*built).WriteAtomically(snapshot_path);
      !st.ok())
    return Fail(st);
  start = Clock::now();
  absl::StatusOr<cmaps::SnapshotFile> file = cmaps::SnapshotFile::Read(snapshot_path);
  if (!file.ok()) return Fail(file.status());
  absl::StatusOr<cmaps::BuiltCollection> loaded = cmaps::FromSnapshot(*file);
  if (!loaded.ok()) return Fail(loaded.status());
  const double load_seconds = Since(start);
  const std::string* section = file->FindSection(cmaps::kDenseDataSectionTag);
  int64_t vertices = 0;
  for (const cmaps::Shape& shape : loaded->shapes) vertices += shape.mesh.num_vertices();
  std::printf(
      "snapshot %.1f MB, of which dense-map data %.1f MB (%.2f MB per shape, %.0f bytes "
      "per vertex); read + decode %.3f s\n",
      std::filesystem::file_size(snapshot_path) / 1e6,
      section ? section->size() / 1e6 : 0.0,
      section ? section->size() / 1e6 / loaded->shapes.size() : 0.0,
      section ? static_cast<double>(section->size()) / vertices : 0.0, load_seconds);
  start = Clock::now();
  double cpu_start = CpuNow();
  absl::StatusOr<std::vector<int>> first = cmaps::DenseNetworkMap(*loaded, 0, 1, dense);
  if (!first.ok()) return Fail(first.status());
  std::printf(
      "first request from the loaded snapshot (%s -> %s, %d vertices, 1 thread): wall "
      "%.4f s, cpu %.4f s\n",
      loaded->shapes[0].name.c_str(), loaded->shapes[1].name.c_str(),
      loaded->shapes[0].mesh.num_vertices(), Since(start), CpuNow() - cpu_start);

  // Every ordered pair, 1 thread, then `threads`.
  const int n = static_cast<int>(loaded->shapes.size());
  std::vector<std::vector<int>> maps(n * n);
  for (const int t : {1, threads}) {
    cmaps::DenseMapOptions options = dense;
    options.num_threads = t;
    Times times;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        start = Clock::now();
        cpu_start = CpuNow();
        absl::StatusOr<std::vector<int>> map =
            cmaps::DenseNetworkMap(*loaded, i, j, options);
        if (!map.ok()) return Fail(map.status());
        times.Add(start, cpu_start);
        if (t == 1) maps[i * n + j] = *std::move(map);
      }
    }
    times.Print(t == 1 ? "per pair, 1 thread" : "per pair, --threads");
    if (t == threads) break;
  }
  if (brute) {
    // Every pair again with the pruned search, each followed by the same pair with the
    // brute-force final search (the method before it), so that both see the same load:
    // their times and how many images agree.
    cmaps::DenseMapOptions options = dense;
    options.num_threads = 1;
    Times times, brute_times;
    int64_t same = 0, total = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        for (const bool pruned : {true, false}) {
          options.pruned_search = pruned;
          start = Clock::now();
          cpu_start = CpuNow();
          absl::StatusOr<std::vector<int>> map =
              cmaps::DenseNetworkMap(*loaded, i, j, options);
          if (!map.ok()) return Fail(map.status());
          (pruned ? times : brute_times).Add(start, cpu_start);
          if (pruned) continue;
          for (size_t v = 0; v < map->size(); ++v) {
            same += (*map)[v] == maps[i * n + j][v];
            ++total;
          }
        }
      }
    }
    times.Print("pruned search, interleaved");
    brute_times.Print("brute-force, interleaved");
    std::printf("images equal to the brute-force search's: %lld of %lld\n",
                static_cast<long long>(same), static_cast<long long>(total));
  }

  if (reference) {
    std::vector<cmaps::ShapeSpectrum> spectra;
    for (const cmaps::Shape& shape : loaded->shapes) {
      absl::StatusOr<cmaps::ShapeSpectrum> s = cmaps::ComputeShapeSpectrum(shape);
      if (!s.ok()) return Fail(s.status());
      spectra.push_back(*std::move(s));
    }
    Times times;
    int64_t same = 0, total = 0;
    double displacement = 0.0;  // |new image - reference image| / sqrt(area)
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        const absl::StatusOr<cmaps::PointMap> phi =
            loaded->maps->network.MapSamples(i, j);
        if (!phi.ok()) return Fail(phi.status());
        start = Clock::now();
        cpu_start = CpuNow();
        const std::vector<int> images = ReferenceImages(
            loaded->shapes[i], spectra[i], loaded->shapes[j], spectra[j], *phi, dense);
        times.Add(start, cpu_start);
        const std::vector<int>& component = spectra[i].laplacian.component_vertices;
        const cmaps::Shape& target = loaded->shapes[j];
        for (size_t c = 0; c < images.size(); ++c) {
          const int now = maps[i * n + j][component[c]];
          const int before = spectra[j].laplacian.component_vertices[images[c]];
          same += now == before;
          displacement +=
              (target.mesh.vertices.row(now) - target.mesh.vertices.row(before)).norm() /
              target.scale;
          ++total;
        }
      }
    }
    times.Print("reference (double, before)");
    std::printf(
        "images equal to the reference: %.2f%% of %lld; mean distance to the reference "
        "image %.5f (units of sqrt(area))\n",
        100.0 * same / total, static_cast<long long>(total), displacement / total);
  }
  std::filesystem::remove_all(work, error);
  return 0;
}
