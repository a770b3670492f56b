#include "map_stream.h"

#include "google/protobuf/io/coded_stream.h"
#include "grpc_status.h"

namespace cmaps::server {

absl::StatusOr<MapRows> ComputeMapRows(const LoadedVersion& version, int i, int j,
                                       v1::MapLevel level, DenseMapCache& cache) {
  MapRows rows;
  if (level == v1::MAP_LEVEL_VERTICES) {
    absl::StatusOr<DenseMap> dense = cache.GetOrCompute(
        {version.serial(), i, j}, [&] { return version.ComputeDenseMap(i, j); });
    if (!dense.ok()) return dense.status();
    rows.target_vertices = *std::move(dense);
    return rows;
  }
  // Samples: the rows `cmaps export --level samples` writes (mapped samples only).
  const Shape& source = version.shape(i);
  const Shape& target = version.shape(j);
  PointMap map(source.num_samples());
  if (i == j) {
    for (int s = 0; s < source.num_samples(); ++s) map[s] = s;
  } else {
    absl::StatusOr<PointMap> computed = version.network().MapSamples(i, j);
    if (!computed.ok()) return computed.status();
    map = *std::move(computed);
  }
  auto targets = std::make_shared<std::vector<int>>();
  for (int s = 0; s < source.num_samples(); ++s) {
    if (map[s] == kUnmapped) continue;
    rows.source_vertices.push_back(source.samples[s]);
    targets->push_back(target.samples[map[s]]);
  }
  rows.target_vertices = std::move(targets);
  return rows;
}

MapRows InitialMapRows(const LoadedVersion& version, int i, int j) {
  const Shape& source = version.shape(i);
  const Shape& target = version.shape(j);
  auto targets = std::make_shared<std::vector<int>>();
  MapRows rows;
  const std::optional<ModelGraph>& graph = version.collection().initial;
  const InitialMap* found = graph ? graph->Find(i, j) : nullptr;
  for (int s = 0; found != nullptr && s < source.num_samples(); ++s) {
    if (found->map[s] == kUnmapped) continue;
    rows.source_vertices.push_back(source.samples[s]);
    targets->push_back(target.samples[found->map[s]]);
  }
  rows.target_vertices = std::move(targets);
  return rows;
}

size_t FillMapChunk(const MapRows& rows, size_t first_row, size_t max_bytes,
                    v1::MapChunk* out) {
  using google::protobuf::io::CodedOutputStream;
  const std::vector<int>& targets = *rows.target_vertices;
  const bool with_sources = !rows.source_vertices.empty();
  // Besides the rows' varints: each packed field's tag and length (at most 1 + 5
  // bytes), and `last` (2 bytes), which may be set after this.
  const size_t fixed = out->ByteSizeLong() + 2 * 6 + 2;
  const size_t budget = max_bytes > fixed ? max_bytes - fixed : 0;
  const size_t row_cap = std::min(targets.size(), first_row + kMapChunkRows);
  size_t end = first_row;
  size_t bytes = 0;
  while (end < row_cap) {
    size_t row_bytes = CodedOutputStream::VarintSize32SignExtended(targets[end]);
    if (with_sources) {
      row_bytes += CodedOutputStream::VarintSize32SignExtended(rows.source_vertices[end]);
    }
    if (bytes + row_bytes > budget && end > first_row) break;
    bytes += row_bytes;
    ++end;
  }
  if (with_sources) {
    out->mutable_source_vertices()->Add(rows.source_vertices.begin() + first_row,
                                        rows.source_vertices.begin() + end);
  }
  out->mutable_target_vertices()->Add(targets.begin() + first_row, targets.begin() + end);
  return end;
}

MapStream::MapStream(grpc::CallbackServerContext* context, const ServiceContext& service,
                     VersionPtr version, std::vector<std::pair<int, int>> pairs,
                     v1::MapLevel level, bool initial)
    : StreamWriter(context, service.pool),
      service_(service),
      version_(std::move(version)),
      pairs_(std::move(pairs)),
      level_(level),
      initial_(initial) {
  Start();
}

grpc::Status MapStream::Work() {
  const auto [i, j] = pairs_[pair_];
  if (initial_) {
    rows_ = InitialMapRows(*version_, i, j);
    have_rows_ = true;
    next_row_ = 0;
    return grpc::Status::OK;
  }
  absl::StatusOr<MapRows> rows =
      ComputeMapRows(*version_, i, j, level_, *service_.dense_maps);
  if (!rows.ok()) return ToGrpcStatus(rows.status());
  rows_ = *std::move(rows);
  have_rows_ = true;
  next_row_ = 0;
  return grpc::Status::OK;
}

Produced MapStream::Next(v1::MapChunk* out) {
  if (pair_ == pairs_.size()) return Produced::kEnd;
  // At the sample level the rows take microseconds: compute them here, in the
  // reaction; at the vertex level the pool does it.
  if (!have_rows_) {
    if (level_ == v1::MAP_LEVEL_VERTICES) return Produced::kNeedsWork;
    if (const grpc::Status status = Work(); !status.ok()) {
      end_status_ = status;
      return Produced::kEnd;
    }
  }
  const std::vector<int>& targets = *rows_.target_vertices;
  out->Clear();
  out->set_version(version_->version());
  out->set_source(version_->shape(pairs_[pair_].first).name);
  out->set_target(version_->shape(pairs_[pair_].second).name);
  out->set_level(level_);
  out->set_initial(initial_);
  out->set_first_row(static_cast<uint32_t>(next_row_));
  out->set_total_rows(static_cast<uint32_t>(targets.size()));
  next_row_ =
      FillMapChunk(rows_, next_row_, service_.limits().max_stream_message_bytes, out);
  if (next_row_ == targets.size()) {
    out->set_last(true);
    ++pair_;
    have_rows_ = false;
    rows_ = {};
  }
  return Produced::kMessage;
}

}  // namespace cmaps::server
