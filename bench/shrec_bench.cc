// shrec_bench: issue 16's table on one class of SHREC'07 watertight
// (../shared/data/shrec07dev, different bodies of one kind): every mesh moved by a
// seeded random rigid motion, the whole `cmaps build` pipeline from the meshes alone,
// then the mean feature-point error / sqrt(area) of the initial and the consistent maps,
// plain and flip-tolerant (the class's Corrs/C.sym.info), the fractions within 0.10 and
// 0.25, and the network's Table 1 statistics (neighbour / cycle means in sigma).
//
//   shrec_bench [--data DIR] [--first N] [--shapes K] [--samples M] [--seed S]
//       [--dense 0|1] [--max-bases B] [--zoomout-final K] [--basis K]
//       [--orientation-weight W] [--reversed 0|1] [--weight-scale W]
//       [--extra-basis K1,K2,...] [--selection K]
//       [--multi-start-above D] [--truth-guides 0|1]
//       [--extremities 0|1] [--alternatives K]
//
// Class: the 20 meshes N .. N+19 (ant is 81, hand 181; the data's README lists all).
// --shapes K takes K of them, evenly spaced (for quick iterations; the table
// is K = 20). Ground truth: line k of Corrs/<id>.vts is feature k of every shape; its
// mirror swaps the lines paired in Corrs/C.sym.info, C = (N - 1) / 20 + 1. Sample maps
// are evaluated by snapping the feature vertex to its nearest sample; --dense 1 also
// evaluates both map sets made dense on vertices (the "consistent, dense").
// The remaining flags override matcher options, for experiments. --truth-guides 1 is
// an oracle for experiments: the features of even lines guide the matcher (as the
// user's maps of `cmaps build --refine-with-matcher`), and only the odd lines are
// evaluated. --extremities 1 sets InitialMapOptions::match_extremities, --alternatives
// its number of extremity matches per pair. Exits 0 with a message when the
// data is absent.
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "bench_flags.h"
#include "cmaps/base/progress.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/mesh/mesh_io.h"
#include "cmaps/mesh/off_writer.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/collection_evaluation.h"
#include "cmaps/shape/shape.h"

namespace {

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "shrec_bench: %s\n", status.ToString().c_str());
  return 1;
}

class StageLog final : public cmaps::ProgressSink {
 public:
  void BeginStage(std::string_view stage, int total) override {
    std::fprintf(stderr, "[%7.1f s] %.*s (%d)\n", Elapsed(),
                 static_cast<int>(stage.size()), stage.data(), total);
  }
  void Advance(int) override {}
  void Note(std::string_view) override {}
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Feature vertex ids: the first value of every line of a Corrs/<id>.vts file.
absl::StatusOr<std::vector<int>> ReadFeatures(const std::filesystem::path& path,
                                              int num_vertices) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat(path.string(), ": cannot open"));
  std::vector<int> ids;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    int id = -1;
    if (!(fields >> id)) continue;
    if (id < 0 || id >= num_vertices) {
      return absl::InvalidArgumentError(
          absl::StrCat(path.string(), ": vertex ", id, " out of range"));
    }
    ids.push_back(id);
  }
  return ids;
}

// Line swap of the class's symmetry: partner[k] (k itself for self-symmetric lines).
std::vector<int> ReadSymmetry(const std::filesystem::path& path, int num_features) {
  std::vector<int> partner(num_features);
  for (int k = 0; k < num_features; ++k) partner[k] = k;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    int a = -1, b = -1;
    if (fields >> a >> b && a >= 0 && b >= 0 && a < num_features && b < num_features) {
      partner[a] = b;
      partner[b] = a;
    }
  }
  return partner;
}

// A seeded random rotation (uniform, from a normalised Gaussian quaternion) and a
// translation of up to one bounding-box diagonal.
void MoveRigidly(cmaps::TriangleMesh& mesh, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
  q.normalize();
  const double diagonal =
      (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm();
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Eigen::RowVector3d shift(uniform(rng), uniform(rng), uniform(rng));
  const Eigen::Matrix3d r = q.toRotationMatrix();
  mesh.vertices = (mesh.vertices * r.transpose()).rowwise() + shift * diagonal;
}

bool ParseFlag(absl::string_view flag, absl::string_view value, cmaps::BuildOptions& o) {
  cmaps::MatcherOptions& m = o.initial.matcher;
  if (flag == "--samples") return absl::SimpleAtoi(value, &o.preprocess.num_samples);
  if (flag == "--max-bases") return absl::SimpleAtoi(value, &o.maps.max_bases);
  if (flag == "--zoomout-final") return absl::SimpleAtoi(value, &m.zoomout.final_size);
  if (flag == "--basis") return absl::SimpleAtoi(value, &m.functional_map.basis_size);
  if (flag == "--orientation-weight") {
    return absl::SimpleAtod(value, &m.functional_map.orientation_weight);
  }
  if (flag == "--multi-start-above") {
    return absl::SimpleAtod(value, &m.multi_start_min_distortion);
  }
  if (flag == "--selection") return absl::SimpleAtoi(value, &m.selection_size);
  if (flag == "--weight-scale") return absl::SimpleAtod(value, &m.weight_scale);
  if (flag == "--extra-basis") {  // comma-separated sizes
    m.extra_basis_sizes.clear();
    for (absl::string_view part : absl::StrSplit(value, ',')) {
      int size = 0;
      if (!absl::SimpleAtoi(part, &size)) return false;
      m.extra_basis_sizes.push_back(size);
    }
    return true;
  }
  if (flag == "--extremities") {
    o.initial.match_extremities = value == "1";
    return value == "0" || value == "1";
  }
  if (flag == "--alternatives") {
    return absl::SimpleAtoi(value, &o.initial.extremity_matcher.alternatives);
  }
  if (flag == "--reversed") {
    m.try_reversed_orientation = value == "1";
    return value == "0" || value == "1";
  }
  return false;
}

// Every flag of the usage above; read with the CLI's parser (bench_flags.h).
const std::vector<cmaps::cli::FlagSpec> kFlags = {{"data", true},
                                                  {"first", true},
                                                  {"shapes", true},
                                                  {"samples", true},
                                                  {"seed", true},
                                                  {"dense", true},
                                                  {"max-bases", true},
                                                  {"zoomout-final", true},
                                                  {"basis", true},
                                                  {"orientation-weight", true},
                                                  {"reversed", true},
                                                  {"weight-scale", true},
                                                  {"extra-basis", true},
                                                  {"selection", true},
                                                  {"multi-start-above", true},
                                                  {"truth-guides", true},
                                                  {"extremities", true},
                                                  {"alternatives", true}};

// The oracle's guides: every ordered pair, the features of even lines, in the CSV of
// maps/initial_map_csv.h.
absl::Status WriteTruthGuides(const std::vector<std::filesystem::path>& files,
                              const std::vector<std::vector<int>>& features,
                              const std::filesystem::path& csv) {
  std::ofstream out(csv);
  out << "source_shape,target_shape,source_vertex,target_vertex\n";
  for (size_t a = 0; a < files.size(); ++a) {
    for (size_t b = 0; b < files.size(); ++b) {
      if (a == b) continue;
      for (size_t k = 0; k < features[a].size(); k += 2) {
        out << files[a].stem().string() << ',' << files[b].stem().string() << ','
            << features[a][k] << ',' << features[b][k] << '\n';
      }
    }
  }
  out.close();
  return out ? absl::OkStatus() : absl::InternalError("cannot write the guides");
}

// The odd lines of `features` (the oracle's held-out features).
std::vector<int> OddLines(const std::vector<int>& features) {
  std::vector<int> out;
  for (size_t k = 1; k < features.size(); k += 2) out.push_back(features[k]);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path data =
      std::filesystem::path(CMAPS_SHARED_DATA_DIR) / "shrec07dev";
  int first = 81, num_shapes = 20;
  uint64_t seed = 1;
  bool truth_guides = false;
  cmaps::CollectionEvaluationOptions evaluation;
  cmaps::BuildOptions options;
  options.preprocess.num_samples = 512;
  const std::optional<cmaps::cli::ParsedFlags> flags =
      cmaps::bench::ParseBenchFlags("shrec_bench", argc, argv, kFlags);
  if (!flags) return 2;
  for (const cmaps::cli::FlagSpec& spec : kFlags) {
    const std::optional<std::string> given = flags->Get(spec.name);
    if (!given) continue;
    const std::string flag = "--" + spec.name;
    const absl::string_view value = *given;
    bool ok = true;
    if (flag == "--data") {
      data = std::string(value);
    } else if (flag == "--first") {
      ok = absl::SimpleAtoi(value, &first) && first >= 1 && (first - 1) % 20 == 0;
    } else if (flag == "--shapes") {
      ok = absl::SimpleAtoi(value, &num_shapes) && num_shapes >= 2 && num_shapes <= 20;
    } else if (flag == "--seed") {
      ok = absl::SimpleAtoi(value, &seed);
    } else if (flag == "--truth-guides") {
      ok = value == "0" || value == "1";
      truth_guides = value == "1";
    } else if (flag == "--dense") {
      ok = value == "0" || value == "1";
      evaluation.dense_vertex_maps = value == "1";
    } else {
      ok = ParseFlag(flag, value, options);
    }
    if (!ok) {
      std::fprintf(stderr, "shrec_bench: bad value for %s: %s\n", flag.c_str(),
                   given->c_str());
      return 2;
    }
  }
  std::error_code error;
  if (!std::filesystem::is_directory(data / "Meshes", error)) {
    std::printf("shrec_bench: %s is absent, nothing to measure\n", data.string().c_str());
    return 0;
  }

  // Moved copies of the selected meshes in a temporary folder, with their features.
  const std::filesystem::path moved = std::filesystem::temp_directory_path() /
                                      ("shrec_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(moved, error);
  std::mt19937_64 rng(seed);
  std::vector<std::filesystem::path> files;
  std::vector<std::vector<int>> features;
  for (int s = 0; s < num_shapes; ++s) {
    const int id = first + (s * 20) / num_shapes;
    absl::StatusOr<cmaps::TriangleMesh> mesh =
        cmaps::LoadMesh(data / "Meshes" / absl::StrCat(id, ".off"));
    if (!mesh.ok()) return Fail(mesh.status());
    MoveRigidly(*mesh, rng);
    files.push_back(moved / absl::StrCat(id, ".off"));
    if (absl::Status st = cmaps::WriteOff(*mesh, files.back()); !st.ok()) return Fail(st);
    absl::StatusOr<std::vector<int>> f =
        ReadFeatures(data / "Corrs" / absl::StrCat(id, ".vts"), mesh->num_vertices());
    if (!f.ok()) return Fail(f.status());
    features.push_back(*std::move(f));
  }
  const int class_id = (first - 1) / 20 + 1;
  const std::vector<int> partner =
      ReadSymmetry(data / "Corrs" / absl::StrCat(class_id, ".sym.info"),
                   static_cast<int>(features.front().size()));

  if (truth_guides) {
    options.initial_maps_csv = moved / "guides.csv";
    options.refine_with_matcher = true;
    if (absl::Status st = WriteTruthGuides(files, features, *options.initial_maps_csv);
        !st.ok()) {
      return Fail(st);
    }
  }
  StageLog progress;
  cmaps::BuildSummary summary;
  absl::StatusOr<cmaps::BuiltCollection> built =
      cmaps::BuildCollection(files, options, progress, &summary);
  const double build_seconds = progress.Elapsed();
  std::filesystem::remove_all(moved, error);
  if (!built.ok()) return Fail(built.status());

  std::vector<cmaps::ShapeGroundTruth> truth;
  for (const cmaps::Shape& shape : built->shapes) {
    const int s = static_cast<int>(
        std::find_if(files.begin(), files.end(),
                     [&](const auto& p) { return p.stem().string() == shape.name; }) -
        files.begin());
    cmaps::ShapeGroundTruth gt;
    std::vector<int> mirrored(features[s].size());
    for (size_t k = 0; k < mirrored.size(); ++k) mirrored[k] = features[s][partner[k]];
    gt.template_to_vertex = truth_guides ? OddLines(features[s]) : features[s];
    gt.template_to_vertex_mirrored = truth_guides ? OddLines(mirrored) : mirrored;
    truth.push_back(std::move(gt));
  }
  absl::StatusOr<cmaps::CollectionAccuracy> accuracy =
      cmaps::EvaluateCollection(*built, truth, evaluation, &progress);
  if (!accuracy.ok()) return Fail(accuracy.status());

  std::printf("class %d..%d, %d shapes, seed %llu\n%s\n%s\n", first, first + 19,
              num_shapes, static_cast<unsigned long long>(seed),
              summary.BriefReport().c_str(), summary.maps.BriefReport().c_str());
  std::printf("%s\n", summary.matcher.BriefReport().c_str());
  std::printf("build %.1f s (initial maps %.1f s)\n", build_seconds,
              summary.matcher.spectrum_seconds + summary.matcher.matching_seconds);
  if (built->maps) {
    const cmaps::QualityReport& q = built->maps->quality;
    std::printf("network (Table 1, sigma): neighbour %.2f / cycle %.2f, %zu base(s)\n",
                q.neighbor.mean, q.cycle.mean, built->maps->bases.size());
  }
  std::printf("\n%s\n", accuracy->Report(built->shapes).c_str());
  return 0;
}
