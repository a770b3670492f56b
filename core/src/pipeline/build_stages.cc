// The staged build (see build_stages.h): each stage's units, their records, and the
// reading of earlier stages' records.
#include "cmaps/pipeline/build_stages.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <system_error>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/initial/dense_map.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/mesh/mesh_validation.h"
#include "cmaps/network/network_codec.h"
#include "cmaps/pipeline/dense_data_codec.h"
#include "cmaps/pipeline/spectrum_codec.h"
#include "cmaps/store/byte_io.h"
#include "cmaps/store/model_graph_codec.h"
#include "cmaps/store/shape_codec.h"
#include "cmaps/store/snapshot_writer.h"
#include "pipeline/internal/shared_cache.h"
#include "pipeline/internal/work_dir.h"

namespace cmaps {
namespace {

using pipeline_internal::SectionOrEmpty;
using pipeline_internal::SharedCache;
using pipeline_internal::WorkDir;

constexpr char kPreprocess[] = "preprocess";
constexpr char kSpectra[] = "spectra";
constexpr char kInitialMaps[] = "initial_maps";
constexpr char kMaps[] = "maps";
constexpr char kAssemble[] = "assemble";

// Record sections.
constexpr char kStatusOk[] = "OKAY";    // preprocess: the shape is in <item>.shape
constexpr char kSkipped[] = "SKIP";     // preprocess: why the input was left out
constexpr char kNote[] = "NOTE";        // preprocess: what loading found
constexpr char kSpectrum[] = "SPEC";    // spectra: EncodeShapeSpectrum
constexpr char kDescriptor[] = "DESC";  // spectra: ShapeDescriptor, f64
constexpr char kPairMap[] = "PMAP";     // initial_maps: weight, distortion, map
constexpr char kPairFailed[] = "FAIL";  // initial_maps: the matcher's error
constexpr char kReport[] = "REPT";      // maps: ConsistentMapsSummary::FullReport

constexpr BuildStage kStages[] = {{kPreprocess, true},
                                  {kSpectra, true},
                                  {kInitialMaps, true},
                                  {kMaps, false},
                                  {kAssemble, false}};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string InputItem(int input) { return absl::StrFormat("%06d", input); }
std::string PairItem(int i, int j) { return absl::StrFormat("%06d-%06d", i, j); }

// What the work directory is a build of: the inputs (with their sizes, so a replaced
// file is noticed) and every option the stages read.
std::string Fingerprint(const StagedBuildInput& input) {
  const BuildOptions& o = input.options;
  std::string text = "cmaps staged build 1\n";
  for (const std::filesystem::path& file : input.files) {
    std::error_code error;
    const uintmax_t size = std::filesystem::file_size(file, error);
    absl::StrAppend(&text, "input ", file.string(), " ", error ? 0 : size, "\n");
  }
  if (o.initial_maps_csv) {
    std::error_code error;
    const uintmax_t size = std::filesystem::file_size(*o.initial_maps_csv, error);
    absl::StrAppend(&text, "initial_maps ", o.initial_maps_csv->string(), " ",
                    error ? 0 : size, "\n");
  }
  absl::StrAppend(&text, "samples ", o.preprocess.num_samples, "\nmetric ",
                  o.preprocess.metric == Metric::kGeodesic ? "geodesic" : "euclidean",
                  "\nskip_invalid ", o.skip_invalid, "\nmin_shapes ", o.min_shapes,
                  "\nmax_bases ", o.maps.max_bases, "\ndense_data ", o.dense_data, "\n");
  return text;
}

// The units of [0, count) that a shard takes: the index-th of `count` equal blocks, so
// a shard of initial_maps (edges sorted by source shape) reads the spectra of few shapes.
std::vector<int> ShardUnits(int count, BuildShard shard) {
  const int64_t begin = int64_t{count} * shard.index / shard.count;
  const int64_t end = int64_t{count} * (shard.index + 1) / shard.count;
  std::vector<int> units;
  for (int64_t u = begin; u < end; ++u) units.push_back(static_cast<int>(u));
  return units;
}

// Runs `compute(unit)` for every unit of the shard whose record is not whole yet, in
// parallel; counts computed and resumed units; the first error (in unit order) wins.
template <typename Compute>
absl::Status RunUnits(const std::vector<int>& units, int num_threads,
                      const std::function<bool(int)>& has_record, ProgressSink& progress,
                      StageReport* report, const Compute& compute) {
  const int count = static_cast<int>(units.size());
  progress.BeginStage(report->stage, count);
  std::vector<absl::Status> errors(count);
  std::atomic<int> done = 0, computed = 0;
  std::atomic<bool> failed = false;
#pragma omp parallel for schedule(dynamic, 1) num_threads(num_threads)
  for (int t = 0; t < count; ++t) {
    if (failed.load() || progress.Cancelled()) continue;
    if (!has_record(units[t])) {
      errors[t] = compute(units[t]);
      if (!errors[t].ok()) failed.store(true);
      ++computed;
    }
    progress.Advance(++done);
  }
  report->shard_units = count;
  report->computed = computed.load();
  report->resumed = done.load() - computed.load();
  for (const absl::Status& error : errors) CMAPS_RETURN_IF_ERROR(error);
  if (progress.Cancelled()) return absl::CancelledError("build cancelled");
  return absl::OkStatus();
}

// One staged build: the work directory and what the stages read from it.
class StagedBuild {
 public:
  StagedBuild(const StagedBuildInput& input, ProgressSink& progress)
      : input_(input),
        options_(input.options),
        work_(input.work_dir),
        progress_(progress) {}

  absl::Status Open() {
    CMAPS_RETURN_IF_ERROR(options_.Validate());
    if (input_.files.empty()) return absl::InvalidArgumentError("no input shape");
    if (options_.refine_with_matcher) {
      return absl::UnimplementedError(
          "refine_with_matcher is not supported by the staged build yet");
    }
    if (options_.initial.match_extremities) {
      // The choice among candidates needs every pair's candidates at once; the
      // shards of initial_maps see only their own pairs.
      return absl::UnimplementedError(
          "match_extremities is not supported by the staged build yet");
    }
    return work_.Open(Fingerprint(input_));
  }

  absl::Status Run(absl::string_view stage, BuildShard shard, StageReport* report) {
    if (stage == kPreprocess) return Preprocess(shard, report);
    if (stage == kSpectra) return Spectra(shard, report);
    if (stage == kInitialMaps) return InitialMaps(shard, report);
    if (stage == kMaps) return Maps(report);
    if (stage == kAssemble) return Assemble(report);
    return absl::InvalidArgumentError(absl::StrCat("no build stage '", stage, "'"));
  }

  bool IsDone(absl::string_view stage) const { return work_.IsDone(stage); }

 private:
  bool matcher() const { return !options_.initial_maps_csv.has_value(); }
  int threads() const { return options_.initial.num_threads; }

  // --- preprocess: one unit per input file ---------------------------------------

  absl::Status PreprocessInput(int i) const {
    MeshReport found;
    absl::StatusOr<TriangleMesh> mesh = LoadMesh(input_.files[i], options_.load, &found);
    SnapshotFile status;
    if (!mesh.ok()) {
      if (!options_.skip_invalid) return mesh.status();
      status.SetSection(kSkipped, std::string(mesh.status().message()));
      return work_.Write(kPreprocess, InputItem(i), status);
    }
    CMAPS_ASSIGN_OR_RETURN(const Shape shape,
                           PreprocessShape(*std::move(mesh), options_.preprocess));
    SnapshotFile record;
    record.SetSection(kShapesSectionTag, EncodeShapes(std::span(&shape, 1)));
    CMAPS_RETURN_IF_ERROR(
        work_.Write(kPreprocess, absl::StrCat(InputItem(i), ".shape"), record));
    status.SetSection(kStatusOk, "");
    if (HasInputFindings(found)) status.SetSection(kNote, found.BriefReport());
    return work_.Write(kPreprocess, InputItem(i), status);
  }

  absl::Status Preprocess(BuildShard shard, StageReport* report) {
    const int count = static_cast<int>(input_.files.size());
    report->units = count;
    return RunUnits(
        ShardUnits(count, shard), threads(),
        [&](int i) { return work_.Has(kPreprocess, InputItem(i)); }, progress_, report,
        [&](int i) { return PreprocessInput(i); });
  }

  std::vector<std::string> PreprocessItems() const {
    std::vector<std::string> items;
    for (size_t i = 0; i < input_.files.size(); ++i) {
      items.push_back(InputItem(static_cast<int>(i)));
      if (work_.Exists(kPreprocess, absl::StrCat(InputItem(i), ".shape"))) {
        items.push_back(absl::StrCat(InputItem(i), ".shape"));
      }
    }
    return items;
  }

  // The inputs that became shapes, in order (the collection's shape i is input
  // valid[i]); the skipped inputs and notes go to `lines`. FailedPrecondition when
  // preprocessing is not complete.
  absl::StatusOr<std::vector<int>> ValidInputs(std::vector<std::string>* lines) const {
    std::vector<int> valid;
    for (size_t i = 0; i < input_.files.size(); ++i) {
      absl::StatusOr<SnapshotFile> status = work_.Read(kPreprocess, InputItem(i));
      if (!status.ok()) return Incomplete(kPreprocess, input_.files[i].string(), status);
      if (const std::string* reason = status->FindSection(kSkipped)) {
        if (lines)
          lines->push_back(
              absl::StrCat("skipped ", input_.files[i].string(), ": ", *reason));
        continue;
      }
      if (const std::string* note = status->FindSection(kNote); note && lines) {
        lines->push_back(absl::StrCat("note: ", *note));
      }
      valid.push_back(static_cast<int>(i));
    }
    if (static_cast<int>(valid.size()) < options_.min_shapes) {
      return absl::InvalidArgumentError(
          absl::StrCat("a collection needs at least ", options_.min_shapes,
                       " valid shapes; got ", valid.size()));
    }
    return valid;
  }

  absl::StatusOr<SnapshotFile> ReadShapeRecord(int input) const {
    return work_.Read(kPreprocess, absl::StrCat(InputItem(input), ".shape"));
  }

  static absl::StatusOr<Shape> DecodeShapeRecord(const SnapshotFile& record) {
    CMAPS_ASSIGN_OR_RETURN(std::vector<Shape> shapes,
                           DecodeShapes(SectionOrEmpty(record, kShapesSectionTag)));
    if (shapes.size() != 1) return absl::DataLossError("a shape record holds one shape");
    return std::move(shapes.front());
  }

  absl::StatusOr<Shape> ReadShape(int input) const {
    CMAPS_ASSIGN_OR_RETURN(const SnapshotFile record, ReadShapeRecord(input));
    return DecodeShapeRecord(record);
  }

  absl::StatusOr<std::vector<Shape>> ReadShapes(const std::vector<int>& valid) const {
    std::vector<Shape> shapes;
    for (const int input : valid) {
      CMAPS_ASSIGN_OR_RETURN(Shape shape, ReadShape(input));
      shapes.push_back(std::move(shape));
    }
    return shapes;
  }

  static absl::Status Incomplete(absl::string_view stage, absl::string_view unit,
                                 const absl::StatusOr<SnapshotFile>& read) {
    if (absl::IsNotFound(read.status())) {
      return absl::FailedPreconditionError(
          absl::StrCat("stage ", stage, " is not complete: no result for ", unit,
                       "; run every shard of it first"));
    }
    return read.status();
  }

  // --- spectra: one unit per shape -----------------------------------------------

  // Per shape: the matcher's spectrum and the shape descriptor (without --initial-maps),
  // the dense-map data (with dense_data), then the unit's own record last.
  absl::Status SpectraOf(int input) const {
    CMAPS_ASSIGN_OR_RETURN(const Shape shape, ReadShape(input));
    const int dense_size = DenseMapOptions{}.zoomout.final_size;
    SnapshotFile record;
    std::optional<DenseShapeData> dense;
    if (matcher()) {
      absl::StatusOr<ShapeSpectrum> spectrum =
          ComputeShapeSpectrum(shape, options_.initial.spectrum);
      if (!spectrum.ok()) {
        return absl::Status(
            spectrum.status().code(),
            absl::StrCat("shape ", shape.name, ": ", spectrum.status().message()));
      }
      const Eigen::VectorXd descriptor =
          ShapeDescriptor(*spectrum, options_.initial.shape_descriptor_size);
      ByteWriter out;
      out.PutArray(descriptor.data(), static_cast<size_t>(descriptor.size()));
      SnapshotFile desc;
      desc.SetSection(kDescriptor, out.Release());
      CMAPS_RETURN_IF_ERROR(
          work_.Write(kSpectra, absl::StrCat(InputItem(input), ".desc"), desc));
      if (options_.dense_data) dense = DenseShapeDataFromSpectrum(*spectrum, dense_size);
      record.SetSection(kSpectrum, EncodeShapeSpectrum(*spectrum));
    } else if (options_.dense_data) {
      CMAPS_ASSIGN_OR_RETURN(
          dense, ComputeDenseShapeData(shape, options_.initial.spectrum, dense_size));
    }
    if (dense) {
      CollectionDenseData one;
      one.shapes.push_back(std::move(dense));
      SnapshotFile dense_record;
      dense_record.SetSection(kDenseDataSectionTag, EncodeDenseData(one));
      CMAPS_RETURN_IF_ERROR(
          work_.Write(kSpectra, absl::StrCat(InputItem(input), ".dense"), dense_record));
    }
    return work_.Write(kSpectra, InputItem(input), record);
  }

  absl::Status Spectra(BuildShard shard, StageReport* report) {
    CMAPS_ASSIGN_OR_RETURN(const std::vector<int> valid, ValidInputs(nullptr));
    const int count = static_cast<int>(valid.size());
    report->units = count;
    return RunUnits(
        ShardUnits(count, shard), threads(),
        [&](int c) { return work_.Has(kSpectra, InputItem(valid[c])); }, progress_,
        report, [&](int c) { return SpectraOf(valid[c]); });
  }

  std::vector<std::string> SpectraItems(const std::vector<int>& valid) const {
    std::vector<std::string> items;
    for (const int input : valid) {
      for (const char* suffix : {"", ".desc", ".dense"}) {
        const std::string item = absl::StrCat(InputItem(input), suffix);
        if (*suffix == '\0' || work_.Exists(kSpectra, item)) items.push_back(item);
      }
    }
    return items;
  }

  absl::StatusOr<ShapeSpectrum> ReadSpectrum(int input, const Shape& shape) const {
    CMAPS_ASSIGN_OR_RETURN(const SnapshotFile record,
                           work_.Read(kSpectra, InputItem(input)));
    return DecodeShapeSpectrum(SectionOrEmpty(record, kSpectrum), shape);
  }

  // --- initial_maps: one unit per model-graph edge (matcher), or the CSV --------

  // SelectPairs over the shape descriptors: every process computes the same edges.
  absl::StatusOr<std::vector<std::pair<int, int>>> ModelGraphEdges(
      const std::vector<int>& valid) const {
    std::vector<Eigen::VectorXd> descriptors;
    for (const int input : valid) {
      absl::StatusOr<SnapshotFile> record =
          work_.Read(kSpectra, absl::StrCat(InputItem(input), ".desc"));
      if (!record.ok()) return Incomplete(kSpectra, input_.files[input].string(), record);
      ByteReader in(SectionOrEmpty(*record, kDescriptor));
      std::vector<double> values;
      CMAPS_RETURN_IF_ERROR(in.GetArray(in.remaining() / sizeof(double), &values));
      descriptors.push_back(Eigen::Map<const Eigen::VectorXd>(
          values.data(), static_cast<Eigen::Index>(values.size())));
    }
    return SelectPairs(descriptors, options_.initial);
  }

  absl::Status InitialMaps(BuildShard shard, StageReport* report) {
    CMAPS_ASSIGN_OR_RETURN(const std::vector<int> valid, ValidInputs(nullptr));
    if (!matcher()) return ImportCsv(shard, valid, report);
    for (const int input : valid) {
      const absl::StatusOr<SnapshotFile> done = work_.Read(kSpectra, InputItem(input));
      if (!done.ok()) return Incomplete(kSpectra, input_.files[input].string(), done);
    }
    CMAPS_ASSIGN_OR_RETURN(const auto edges, ModelGraphEdges(valid));
    const std::vector<int> units = ShardUnits(static_cast<int>(edges.size()), shard);
    report->units = static_cast<int>(edges.size());
    // Every thread holds two of each; the rest keep a shape's run of source edges and
    // its most recent targets at hand.
    const int capacity = 2 * threads() + 16;
    SharedCache<Shape> shapes([&](int c) { return ReadShape(valid[c]); }, capacity);
    SharedCache<ShapeSpectrum> spectra(
        [&](int c) -> absl::StatusOr<ShapeSpectrum> {
          CMAPS_ASSIGN_OR_RETURN(const std::shared_ptr<const Shape> shape, shapes.Get(c));
          return ReadSpectrum(valid[c], *shape);
        },
        capacity);
    for (const int p : units) {
      for (const int c : {edges[p].first, edges[p].second}) {
        shapes.Expect(c);
        spectra.Expect(c);
      }
    }
    const auto has = [&](int p) {
      const bool whole =
          work_.Has(kInitialMaps, PairItem(edges[p].first, edges[p].second));
      if (whole) {
        for (const int c : {edges[p].first, edges[p].second}) {
          shapes.Release(c);
          spectra.Release(c);
        }
      }
      return whole;
    };
    return RunUnits(units, threads(), has, progress_, report, [&](int p) {
      const auto [i, j] = edges[p];
      absl::Status status = MatchEdge(i, j, shapes, spectra);
      for (const int c : {i, j}) {
        shapes.Release(c);
        spectra.Release(c);
      }
      return status;
    });
  }

  // The matcher on one edge; a failed match is a record too (the edge is left out of
  // M_init, as in ComputeInitialMaps), only I/O errors fail the unit.
  absl::Status MatchEdge(int i, int j, SharedCache<Shape>& shapes,
                         SharedCache<ShapeSpectrum>& spectra) const {
    CMAPS_ASSIGN_OR_RETURN(const std::shared_ptr<const Shape> si, shapes.Get(i));
    CMAPS_ASSIGN_OR_RETURN(const std::shared_ptr<const Shape> sj, shapes.Get(j));
    CMAPS_ASSIGN_OR_RETURN(const std::shared_ptr<const ShapeSpectrum> pi, spectra.Get(i));
    CMAPS_ASSIGN_OR_RETURN(const std::shared_ptr<const ShapeSpectrum> pj, spectra.Get(j));
    const absl::StatusOr<PairwiseMatch> match =
        MatchShapes(*si, *pi, *sj, *pj, options_.initial.matcher);
    SnapshotFile record;
    if (match.ok()) {
      ByteWriter out;
      out.Put<double>(match->weight);
      out.Put<double>(match->distortion);
      out.Put<uint64_t>(match->map.size());
      for (const int t : match->map) out.Put<int32_t>(t);
      record.SetSection(kPairMap, out.Release());
    } else {
      ByteWriter out;
      out.Put<int32_t>(static_cast<int32_t>(match.status().code()));
      out.PutString(std::string(match.status().message()));
      record.SetSection(kPairFailed, out.Release());
    }
    return work_.Write(kInitialMaps, PairItem(i, j), record);
  }

  // With --initial-maps the CSV is one unit (of shard 0): it is read against every
  // shape's samples at once.
  absl::Status ImportCsv(BuildShard shard, const std::vector<int>& valid,
                         StageReport* report) {
    report->units = 1;
    std::vector<int> units;
    if (shard.index == 0) units.push_back(0);
    return RunUnits(
        units, 1, [&](int) { return work_.Has(kInitialMaps, "csv"); }, progress_, report,
        [&](int) -> absl::Status {
          CMAPS_ASSIGN_OR_RETURN(const std::vector<Shape> shapes, ReadShapes(valid));
          CMAPS_ASSIGN_OR_RETURN(const ModelGraph graph,
                                 ReadModelGraphCsv(*options_.initial_maps_csv, shapes));
          SnapshotFile record;
          record.SetSection(kModelGraphSectionTag, EncodeModelGraph(graph));
          return work_.Write(kInitialMaps, "csv", record);
        });
  }

  absl::StatusOr<std::vector<std::string>> InitialMapItems(
      const std::vector<int>& valid) const {
    if (!matcher()) return std::vector<std::string>{"csv"};
    CMAPS_ASSIGN_OR_RETURN(const auto edges, ModelGraphEdges(valid));
    std::vector<std::string> items;
    for (const auto& [i, j] : edges) items.push_back(PairItem(i, j));
    return items;
  }

  // M_init from the edge records, in edge order, as ComputeInitialMaps adds them.
  absl::StatusOr<ModelGraph> ReadModelGraph(const std::vector<int>& valid,
                                            std::span<const Shape> shapes,
                                            std::vector<std::string>* lines) const {
    if (!matcher()) {
      absl::StatusOr<SnapshotFile> record = work_.Read(kInitialMaps, "csv");
      if (!record.ok()) return Incomplete(kInitialMaps, "the initial-maps CSV", record);
      return DecodeModelGraph(SectionOrEmpty(*record, kModelGraphSectionTag), shapes);
    }
    CMAPS_ASSIGN_OR_RETURN(const auto edges, ModelGraphEdges(valid));
    const int n = static_cast<int>(shapes.size());
    ModelGraph graph(n);
    const std::vector<int> samples = SampleCounts(shapes);
    int failed = 0;
    for (const auto& [i, j] : edges) {
      absl::StatusOr<SnapshotFile> record = work_.Read(kInitialMaps, PairItem(i, j));
      if (!record.ok()) return Incomplete(kInitialMaps, PairItem(i, j), record);
      InitialMap map;
      absl::Status status;
      CMAPS_RETURN_IF_ERROR(DecodeEdge(*record, i, j, &map, &status));
      if (status.ok()) status = graph.AddMap(std::move(map), samples);
      if (!status.ok()) {
        ++failed;
        lines->push_back(absl::StrCat("initial map ", shapes[i].name, " -> ",
                                      shapes[j].name, " left out: ", status.ToString()));
      }
    }
    if (!graph.IsConnected()) {
      return absl::FailedPreconditionError(
          absl::StrCat("the model graph is not connected: ", failed, " of ", edges.size(),
                       " pairs failed"));
    }
    return graph;
  }

  // An edge record: the map i -> j into *map, or the matcher's error into *match.
  static absl::Status DecodeEdge(const SnapshotFile& record, int i, int j,
                                 InitialMap* map, absl::Status* match) {
    if (const std::string* failed = record.FindSection(kPairFailed)) {
      ByteReader in(*failed);
      CMAPS_ASSIGN_OR_RETURN(const int32_t code, in.Get<int32_t>());
      CMAPS_ASSIGN_OR_RETURN(const std::string message, in.GetString());
      *match = absl::Status(code > 0 && code <= 16 ? static_cast<absl::StatusCode>(code)
                                                   : absl::StatusCode::kUnknown,
                            message);
      return absl::OkStatus();
    }
    ByteReader in(SectionOrEmpty(record, kPairMap));
    map->source = i;
    map->target = j;
    CMAPS_ASSIGN_OR_RETURN(map->weight, in.Get<double>());
    CMAPS_ASSIGN_OR_RETURN(const double distortion, in.Get<double>());
    (void)distortion;  // kept in the record for reports
    CMAPS_ASSIGN_OR_RETURN(const std::vector<int32_t> images, in.GetVector<int32_t>());
    map->map.assign(images.begin(), images.end());
    *match = absl::OkStatus();
    return absl::OkStatus();
  }

  // --- maps: the base-shape loop over the whole collection ----------------------

  absl::Status Maps(StageReport* report) {
    report->units = report->shard_units = 1;
    if (work_.Has(kMaps, "result")) {
      report->resumed = 1;
      return absl::OkStatus();
    }
    CMAPS_ASSIGN_OR_RETURN(const std::vector<int> valid, ValidInputs(nullptr));
    CMAPS_ASSIGN_OR_RETURN(const std::vector<Shape> shapes, ReadShapes(valid));
    CMAPS_ASSIGN_OR_RETURN(const ModelGraph initial,
                           ReadModelGraph(valid, shapes, &report->lines));
    for (const std::string& line : report->lines) progress_.Note(line);
    ConsistentMapsSummary summary;
    CMAPS_ASSIGN_OR_RETURN(const ConsistentMaps maps,
                           ComputeConsistentMaps(initial, shapes, CollectionSigma(shapes),
                                                 options_.maps, progress_, &summary));
    SnapshotFile record;
    record.SetSection(kModelGraphSectionTag, EncodeModelGraph(initial));
    record.SetSection(kNetworkSectionTag, EncodeNetwork(maps.network));
    record.SetSection(kReport, summary.FullReport());
    CMAPS_RETURN_IF_ERROR(work_.Write(kMaps, "result", record));
    report->computed = 1;
    report->lines.push_back(summary.BriefReport());
    return absl::OkStatus();
  }

  // --- assemble: the snapshot ----------------------------------------------------

  absl::Status Assemble(StageReport* report) {
    report->units = report->shard_units = report->computed = 1;
    CMAPS_ASSIGN_OR_RETURN(const std::vector<int> valid, ValidInputs(&report->lines));
    progress_.BeginStage(kAssemble, 1);
    absl::StatusOr<SnapshotFile> result = work_.Read(kMaps, "result");
    if (!result.ok()) return Incomplete(kMaps, "the collection", result);
    // The snapshot goes to the file section by section, in SnapshotFile's order (by
    // tag), each built from the records one shape at a time: its bytes are those of the
    // one-process build's SnapshotFile, which would hold the whole collection.
    std::vector<SnapshotWriter::Section> sections;
    if (options_.dense_data) sections.push_back({kDenseDataSectionTag});
    sections.push_back({kModelGraphSectionTag});
    sections.push_back({kNetworkSectionTag});
    sections.push_back({kShapesSectionTag});
    CMAPS_ASSIGN_OR_RETURN(SnapshotWriter out,
                           SnapshotWriter::Create(input_.out, std::move(sections)));
    if (options_.dense_data) CMAPS_RETURN_IF_ERROR(WriteDenseData(valid, out));
    for (const char* tag : {kModelGraphSectionTag, kNetworkSectionTag}) {
      CMAPS_RETURN_IF_ERROR(out.BeginSection(tag));
      CMAPS_RETURN_IF_ERROR(out.Append(SectionOrEmpty(*result, tag)));
    }
    CMAPS_RETURN_IF_ERROR(WriteShapes(valid, /*decoded=*/options_.dense_data, out));
    const std::string maps_report = SectionOrEmpty(*result, kReport);
    report->lines.push_back(maps_report.substr(0, maps_report.find('\n')));
    CMAPS_RETURN_IF_ERROR(out.Commit());
    progress_.Advance(1);
    return absl::OkStatus();
  }

  // Section SHPS from the shape records' own bytes. EncodeShapes of n shapes is u64 n
  // then each shape's encoding, and a record holds EncodeShapes of its one shape, so
  // each record goes in as it is after its count. Unless WriteDenseData `decoded` them
  // already, each is decoded first (and dropped), so that a damaged record fails the
  // stage as ReadShape would.
  absl::Status WriteShapes(const std::vector<int>& valid, bool decoded,
                           SnapshotWriter& out) const {
    const size_t count_size = EncodeShapes({}).size();
    ByteWriter count;
    count.Put<uint64_t>(valid.size());
    CMAPS_RETURN_IF_ERROR(out.BeginSection(kShapesSectionTag));
    CMAPS_RETURN_IF_ERROR(out.Append(count.bytes()));
    for (const int input : valid) {
      CMAPS_ASSIGN_OR_RETURN(const SnapshotFile record, ReadShapeRecord(input));
      if (!decoded) CMAPS_RETURN_IF_ERROR(DecodeShapeRecord(record).status());
      const std::string_view bytes = SectionOrEmpty(record, kShapesSectionTag);
      CMAPS_RETURN_IF_ERROR(out.Append(bytes.substr(count_size)));
    }
    return absl::OkStatus();
  }

  // Section DENS from the spectra stage's dense records, as WriteShapes: EncodeDenseData
  // of n shapes is magic, version and u32 n (dense_data_codec.h), then each shape's
  // flag and data; a record holds that of its one shape. Each record is decoded against
  // its shape first, so that a damaged one fails the stage.
  absl::Status WriteDenseData(const std::vector<int>& valid, SnapshotWriter& out) const {
    const std::string empty = EncodeDenseData(CollectionDenseData{});
    const std::string_view magic_and_version =
        std::string_view(empty).substr(0, empty.size() - sizeof(uint32_t));
    ByteWriter prefix;
    prefix.PutArray(magic_and_version.data(), magic_and_version.size());
    prefix.Put<uint32_t>(static_cast<uint32_t>(valid.size()));
    CMAPS_RETURN_IF_ERROR(out.BeginSection(kDenseDataSectionTag));
    CMAPS_RETURN_IF_ERROR(out.Append(prefix.bytes()));
    for (const int input : valid) {
      CMAPS_ASSIGN_OR_RETURN(const Shape shape, ReadShape(input));
      const std::string item = absl::StrCat(InputItem(input), ".dense");
      absl::StatusOr<SnapshotFile> record = work_.Read(kSpectra, item);
      if (!record.ok()) return Incomplete(kSpectra, input_.files[input].string(), record);
      const std::string_view bytes = SectionOrEmpty(*record, kDenseDataSectionTag);
      CMAPS_RETURN_IF_ERROR(DecodeDenseData(bytes, std::span(&shape, 1)).status());
      CMAPS_RETURN_IF_ERROR(out.Append(bytes.substr(empty.size())));
    }
    return absl::OkStatus();
  }

 public:
  // The unit records of a complete stage, for its DIR/<stage>.done.
  absl::StatusOr<std::vector<std::string>> Items(absl::string_view stage) const {
    if (stage == kPreprocess) return PreprocessItems();
    if (stage == kMaps) return std::vector<std::string>{"result"};
    CMAPS_ASSIGN_OR_RETURN(const std::vector<int> valid, ValidInputs(nullptr));
    if (stage == kSpectra) return SpectraItems(valid);
    return InitialMapItems(valid);
  }

  // Writes DIR/<stage>.done when every unit of the stage has its record.
  absl::StatusOr<bool> MarkIfComplete(absl::string_view stage) const {
    if (stage == kAssemble) return true;
    absl::StatusOr<std::vector<std::string>> items = Items(stage);
    if (!items.ok()) return false;
    return work_.MarkDoneIfComplete(stage, *items);
  }

 private:
  const StagedBuildInput& input_;
  const BuildOptions& options_;
  WorkDir work_;
  ProgressSink& progress_;
};

absl::Status RunStage(StagedBuild& build, absl::string_view stage, BuildShard shard,
                      StageReport* report) {
  const auto start = std::chrono::steady_clock::now();
  report->stage = std::string(stage);
  CMAPS_RETURN_IF_ERROR(build.Run(stage, shard, report));
  CMAPS_ASSIGN_OR_RETURN(report->complete, build.MarkIfComplete(stage));
  report->seconds = SecondsSince(start);
  return absl::OkStatus();
}

}  // namespace

std::span<const BuildStage> BuildStages() { return kStages; }

absl::StatusOr<BuildShard> ParseBuildShard(absl::string_view text) {
  const std::vector<absl::string_view> parts = absl::StrSplit(text, '/');
  BuildShard shard;
  if (parts.size() != 2 || !absl::SimpleAtoi(parts[0], &shard.index) ||
      !absl::SimpleAtoi(parts[1], &shard.count) || shard.count < 1 ||
      shard.count > 100000 || shard.index < 0 || shard.index >= shard.count) {
    return absl::InvalidArgumentError(
        absl::StrCat("a shard is K/N with 0 <= K < N <= 100000, got '", text, "'"));
  }
  return shard;
}

std::string StageReport::BriefReport() const {
  if (skipped) return absl::StrCat(stage, ": complete, skipped");
  return absl::StrFormat(
      "%s: %d of %d unit(s) in this shard, %d computed, %d resumed; "
      "%.2fs; stage %s",
      stage, shard_units, units, computed, resumed, seconds,
      complete ? "complete" : "not complete yet (other shards)");
}

absl::Status RunBuildStage(const StagedBuildInput& input, absl::string_view stage,
                           BuildShard shard, ProgressSink& progress,
                           StageReport* report) {
  StageReport local;
  if (report == nullptr) report = &local;
  const auto known = std::find_if(std::begin(kStages), std::end(kStages),
                                  [&](const BuildStage& s) { return s.name == stage; });
  if (known == std::end(kStages)) {
    return absl::InvalidArgumentError(absl::StrCat("no build stage '", stage, "'"));
  }
  if (!known->shardable && shard.count > 1) shard = {0, 1};  // whole: shard 0 runs it
  if (!known->shardable && shard.index != 0) return absl::OkStatus();
  StagedBuild build(input, progress);
  CMAPS_RETURN_IF_ERROR(build.Open());
  return RunStage(build, stage, shard, report);
}

absl::StatusOr<std::vector<StageReport>> RunAllBuildStages(const StagedBuildInput& input,
                                                           ProgressSink& progress) {
  StagedBuild build(input, progress);
  CMAPS_RETURN_IF_ERROR(build.Open());
  std::vector<StageReport> reports;
  for (const BuildStage& stage : kStages) {
    StageReport report;
    report.stage = std::string(stage.name);
    if (stage.name != kAssemble && build.IsDone(stage.name)) {
      report.skipped = report.complete = true;
      progress.Note(absl::StrCat("stage ", stage.name, ": complete in ",
                                 input.work_dir.string(), ", skipped"));
    } else {
      CMAPS_RETURN_IF_ERROR(RunStage(build, stage.name, {0, 1}, &report));
    }
    reports.push_back(std::move(report));
  }
  return reports;
}

}  // namespace cmaps
