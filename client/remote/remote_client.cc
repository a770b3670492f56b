#include "remote/remote_client.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/input_file.h"
#include "convert/attribute_kind.h"
#include "remote/grpc_errors.h"

namespace cmaps::cli::remote {
namespace {

// Unary calls answer in well under a second (statistics: tens of ms the first time);
// the deadline only keeps a wedged server from hanging the command forever.
constexpr std::chrono::seconds kUnaryDeadline(300);

}  // namespace

RemoteClient::RemoteClient(std::string address, std::string token,
                           std::shared_ptr<grpc::ChannelCredentials> credentials)
    : address_(std::move(address)),
      token_(std::move(token)),
      channel_(grpc::CreateChannel(address_, std::move(credentials))),
      collections_(v1::Collections::NewStub(channel_)),
      maps_(v1::Maps::NewStub(channel_)),
      transfer_(v1::Transfer::NewStub(channel_)) {}

std::unique_ptr<grpc::ClientContext> RemoteClient::NewContext(bool with_deadline) const {
  auto context = std::make_unique<grpc::ClientContext>();
  if (with_deadline)
    context->set_deadline(std::chrono::system_clock::now() + kUnaryDeadline);
  if (!token_.empty()) context->AddMetadata("authorization", "Bearer " + token_);
  return context;
}

absl::Status RemoteClient::Error(const grpc::Status& status,
                                 absl::string_view rpc) const {
  return FromGrpcStatus(status, rpc, address_);
}

absl::StatusOr<v1::BuildJob> RemoteClient::UploadBuild(
    const v1::BuildHeader& header, std::span<const std::filesystem::path> files) {
  if (static_cast<int>(files.size()) != header.files_size()) {
    return absl::InternalError("UploadBuild: one path per declared file");
  }
  const auto context = NewContext(/*with_deadline=*/false);
  v1::BuildJob job;
  auto writer = collections_->BuildCollection(context.get(), &job);
  v1::BuildUpload message;
  *message.mutable_header() = header;
  // A failed Write means the server has ended the call: its status says why.
  bool writing = writer->Write(message);
  std::string buffer(kUploadChunkBytes, '\0');
  for (size_t f = 0; writing && f < files.size(); ++f) {
    // A FIFO or a device is refused by the open itself (base/input_file.h).
    absl::StatusOr<InputFile> file = InputFile::Open(files[f]);
    if (!file.ok()) {
      context->TryCancel();
      writer->Finish();
      return file.status();
    }
    const std::unique_ptr<std::istream> stream = file->Stream();
    std::istream& in = *stream;
    uint64_t offset = 0;
    while (writing && in) {
      in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      const size_t got = static_cast<size_t>(in.gcount());
      if (got == 0) break;
      message.Clear();
      v1::FileChunk* chunk = message.mutable_chunk();
      chunk->set_file(static_cast<uint32_t>(f));
      chunk->set_offset(offset);
      chunk->set_data(buffer.data(), got);
      offset += got;
      writing = writer->Write(message);
    }
  }
  if (writing) writer->WritesDone();
  const grpc::Status status = writer->Finish();
  if (!status.ok()) return Error(status, "Collections.BuildCollection");
  return job;
}

absl::StatusOr<v1::BuildEvent> RemoteClient::WatchBuild(
    const std::string& job_id,
    const std::function<void(const v1::BuildEvent&)>& on_event) {
  const auto context = NewContext(/*with_deadline=*/false);
  v1::WatchBuildRequest request;
  request.set_job_id(job_id);
  {
    const std::lock_guard<std::mutex> lock(watch_mutex_);
    watch_context_ = context.get();
  }
  auto reader = collections_->WatchBuild(context.get(), request);
  v1::BuildEvent event, last;
  bool any = false;
  while (reader->Read(&event)) {
    on_event(event);
    last = event;
    any = true;
  }
  const grpc::Status status = reader->Finish();
  {
    const std::lock_guard<std::mutex> lock(watch_mutex_);
    watch_context_ = nullptr;
  }
  if (!status.ok()) return Error(status, "Collections.WatchBuild");
  if (!any) return absl::UnavailableError("WatchBuild ended without any event");
  return last;
}

void RemoteClient::StopWatching() {
  const std::lock_guard<std::mutex> lock(watch_mutex_);
  if (watch_context_ != nullptr) watch_context_->TryCancel();
}

absl::StatusOr<v1::BuildJob> RemoteClient::CancelBuild(const std::string& job_id) {
  const auto context = NewContext();
  // Called on Ctrl-C: the user is waiting, and the server answers at once.
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  v1::CancelBuildRequest request;
  request.set_job_id(job_id);
  v1::BuildJob job;
  const grpc::Status status = collections_->CancelBuild(context.get(), request, &job);
  if (!status.ok()) return Error(status, "Collections.CancelBuild");
  return job;
}

absl::StatusOr<v1::CollectionInfo> RemoteClient::GetCollection(
    const v1::CollectionRef& ref) {
  const auto context = NewContext();
  v1::GetCollectionRequest request;
  *request.mutable_ref() = ref;
  v1::CollectionInfo info;
  const grpc::Status status = collections_->GetCollection(context.get(), request, &info);
  if (!status.ok()) return Error(status, "Collections.GetCollection");
  return info;
}

absl::Status RemoteClient::GetMaps(
    const v1::GetMapsRequest& request,
    const std::function<absl::Status(const v1::MapChunk&)>& consume) {
  const auto context = NewContext(/*with_deadline=*/false);
  auto reader = maps_->GetMaps(context.get(), request);
  v1::MapChunk chunk;
  absl::Status consumed;
  while (consumed.ok() && reader->Read(&chunk)) consumed = consume(chunk);
  if (!consumed.ok()) {
    context->TryCancel();
    reader->Finish();
    return consumed;
  }
  return Error(reader->Finish(), "Maps.GetMaps");
}

absl::StatusOr<v1::LookupPointsResponse> RemoteClient::LookupPoints(
    const v1::LookupPointsRequest& request) {
  const auto context = NewContext();
  v1::LookupPointsResponse response;
  const grpc::Status status = maps_->LookupPoints(context.get(), request, &response);
  if (!status.ok()) return Error(status, "Maps.LookupPoints");
  return response;
}

absl::StatusOr<v1::CycleStats> RemoteClient::GetCycleStats(const v1::CollectionRef& ref) {
  const auto context = NewContext();
  v1::GetCycleStatsRequest request;
  *request.mutable_ref() = ref;
  v1::CycleStats stats;
  const grpc::Status status = maps_->GetCycleStats(context.get(), request, &stats);
  if (!status.ok()) return Error(status, "Maps.GetCycleStats");
  return stats;
}

namespace {

// The messages of one channel's values, in vertex order.
void WriteChannel(const AttributeChannel& channel, uint32_t index,
                  const std::function<bool(const v1::TransferRequest&)>& write) {
  const bool labels = channel.kind == AttributeKind::kLabel;
  const int64_t per_vertex = labels ? 1 : channel.components;
  const int64_t vertices_per_chunk =
      std::max<int64_t>(1, kTransferChunkValues / std::max<int64_t>(1, per_vertex));
  const int64_t vertices = channel.num_vertices();
  v1::TransferRequest message;
  for (int64_t first = 0; first < vertices; first += vertices_per_chunk) {
    const int64_t end = std::min(vertices, first + vertices_per_chunk);
    message.Clear();
    v1::AttributeChunk* chunk = message.mutable_chunk();
    chunk->set_channel(index);
    chunk->set_first_vertex(static_cast<uint32_t>(first));
    if (labels) {
      chunk->mutable_labels()->Add(channel.labels.begin() + first,
                                   channel.labels.begin() + end);
    } else {
      chunk->mutable_values()->Add(channel.values.begin() + first * per_vertex,
                                   channel.values.begin() + end * per_vertex);
    }
    if (!write(message)) return;
  }
}

// Appends one result chunk to the channels, checking that chunks arrive in order.
absl::Status TakeResult(const v1::AttributeChunk& chunk,
                        std::vector<AttributeChannel>& channels) {
  if (chunk.channel() >= channels.size()) {
    return absl::DataLossError(
        absl::StrCat("the server sent values of channel ", chunk.channel()));
  }
  AttributeChannel& channel = channels[chunk.channel()];
  if (chunk.first_vertex() != channel.num_vertices()) {
    return absl::DataLossError(absl::StrCat("the server sent vertex ",
                                            chunk.first_vertex(), " of channel '",
                                            channel.name, "' out of order"));
  }
  if (channel.kind == AttributeKind::kLabel) {
    channel.labels.insert(channel.labels.end(), chunk.labels().begin(),
                          chunk.labels().end());
  } else {
    channel.values.insert(channel.values.end(), chunk.values().begin(),
                          chunk.values().end());
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<TransferredAttributes> RemoteClient::TransferAttributes(
    const v1::CollectionRef& ref, const std::string& source, const std::string& target,
    std::span<const AttributeChannel> channels) {
  const auto context = NewContext(/*with_deadline=*/false);
  auto stream = transfer_->TransferAttributes(context.get());
  v1::TransferRequest message;
  v1::TransferHeader* header = message.mutable_header();
  *header->mutable_ref() = ref;
  header->set_source(source);
  header->set_target(target);
  TransferredAttributes result;
  for (const AttributeChannel& channel : channels) {
    v1::AttributeChannel* declared = header->add_channels();
    declared->set_name(channel.name);
    declared->set_kind(convert::ToProtoKind(channel.kind));
    declared->set_components(channel.components);
    result.channels.push_back(
        {channel.name, channel.kind, channel.components, /*values=*/{}, /*labels=*/{}});
  }
  // The server reads the whole upload before it answers, so writing everything first
  // cannot deadlock; a failed write means it has ended the call (its status says why).
  bool writing = stream->Write(message);
  const auto write = [&](const v1::TransferRequest& m) {
    return writing = writing && stream->Write(m);
  };
  for (size_t k = 0; writing && k < channels.size(); ++k)
    WriteChannel(channels[k], static_cast<uint32_t>(k), write);
  if (writing) stream->WritesDone();

  v1::TransferResult answer;
  absl::Status taken;
  bool first = true;
  while (taken.ok() && stream->Read(&answer)) {
    result.version = answer.version();
    if (first) {
      result.target_vertices = answer.target_vertices();
      first = false;
    }
    if (answer.has_chunk()) taken = TakeResult(answer.chunk(), result.channels);
  }
  if (!taken.ok()) {
    context->TryCancel();
    stream->Finish();
    return taken;
  }
  const grpc::Status status = stream->Finish();
  if (!status.ok()) return Error(status, "Transfer.TransferAttributes");
  for (const AttributeChannel& channel : result.channels) {
    if (const absl::Status valid = channel.Validate(result.target_vertices);
        !valid.ok()) {
      return absl::DataLossError(absl::StrCat("the server's answer for channel '",
                                              channel.name, "': ", valid.message()));
    }
  }
  return result;
}

}  // namespace cmaps::cli::remote
