// `cmaps --server A transfer`: the attribute goes up to the server, which carries it
// through its dense map phi_ji (Transfer.TransferAttributes); the outputs are written
// as the in-process `cmaps transfer` writes them (transfer/transfer_outputs.h). The
// client holds no meshes of the collection, so writing the target mesh or a picture
// needs the mesh files (--target-mesh, and --source-mesh unless the attribute file is
// the source's mesh).
#include <cstdio>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/output_paths.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/mesh/mesh_io.h"
#include "remote/remote_command.h"
#include "transfer/attribute_readers.h"
#include "transfer/transfer_flags.h"
#include "transfer/transfer_outputs.h"

namespace cmaps::cli::remote {
namespace {

constexpr char kHelp[] =
    R"(usage: cmaps --server HOST:PORT transfer --collection NAME [--version N]
                    --source SHAPE --target SHAPE --attribute FILE [--kind KIND]
                    --out FILE [--target-mesh FILE] [--source-mesh FILE]
                    [--picture FILE]

Carries a per-vertex attribute of the source shape to the target shape through the
server's dense vertex map phi_ji (Transfer.TransferAttributes): target vertex v takes
the value of source vertex phi_ji(v). Flags and outputs as `cmaps transfer --help`
describes them, plus:

  --target-mesh FILE   the target's mesh file (as uploaded): needed for a .ply or
                       .obj --out and for --picture
  --source-mesh FILE   the source's mesh file, for --picture (default: the --attribute
                       file when it is a .ply or .obj)
)";

absl::StatusOr<std::optional<TriangleMesh>> LoadOptionalMesh(const ParsedFlags& flags,
                                                             const std::string& flag) {
  const std::optional<std::string> path = flags.Get(flag);
  if (!path) return std::optional<TriangleMesh>();
  absl::StatusOr<TriangleMesh> mesh = LoadMesh(*path);
  if (!mesh.ok()) return mesh.status();
  return std::optional<TriangleMesh>(*std::move(mesh));
}

// As `cmaps transfer`: the outputs against each other and the local inputs, before
// anything is asked of the server.
absl::Status CheckTransferPaths(const ParsedFlags& flags, const TransferFlags& transfer) {
  std::vector<NamedPath> outputs = {{"--out", transfer.outputs.out}};
  if (transfer.outputs.picture)
    outputs.push_back({"--picture", *transfer.outputs.picture});
  std::vector<NamedPath> inputs = {{"--attribute", transfer.attribute}};
  for (const char* mesh : {"source-mesh", "target-mesh"}) {
    if (const std::optional<std::string> path = flags.Get(mesh)) {
      inputs.push_back({absl::StrCat("--", mesh), *path});
    }
  }
  return ::cmaps::CheckOutputPaths(outputs, inputs);
}

absl::Status Transfer(RemoteClient& client, const ParsedFlags& flags,
                      const TransferFlags& transfer) {
  CMAPS_RETURN_IF_ERROR(CheckTransferPaths(flags, transfer));
  absl::StatusOr<v1::CollectionRef> ref = CollectionRefFromFlags(flags);
  if (!ref.ok()) return ref.status();
  absl::StatusOr<v1::CollectionInfo> info = client.GetCollection(*ref);
  if (!info.ok()) return info.status();
  ref->set_version(info->version());  // the shapes just described
  absl::StatusOr<const v1::ShapeInfo*> source = FindShape(*info, transfer.source);
  if (!source.ok()) return source.status();
  absl::StatusOr<const v1::ShapeInfo*> target = FindShape(*info, transfer.target);
  if (!target.ok()) return target.status();

  std::optional<TriangleMesh> attribute_mesh;
  absl::StatusOr<AttributeChannel> channel = ReadSourceAttribute(
      transfer.attribute, (*source)->num_vertices(), transfer.kind, &attribute_mesh);
  if (!channel.ok()) return channel.status();
  absl::StatusOr<std::optional<TriangleMesh>> source_mesh =
      LoadOptionalMesh(flags, "source-mesh");
  if (!source_mesh.ok()) return source_mesh.status();
  if (!*source_mesh) *source_mesh = std::move(attribute_mesh);
  absl::StatusOr<std::optional<TriangleMesh>> target_mesh =
      LoadOptionalMesh(flags, "target-mesh");
  if (!target_mesh.ok()) return target_mesh.status();

  absl::StatusOr<TransferredAttributes> carried =
      client.TransferAttributes(*ref, transfer.source, transfer.target,
                                std::span<const AttributeChannel>(&*channel, 1));
  if (!carried.ok()) return carried.status();
  if (carried->channels.size() != 1) {
    return absl::DataLossError("the server answered with the wrong number of channels");
  }
  TransferOutputs outputs = transfer.outputs;
  outputs.source_name = transfer.source;
  outputs.target_name = transfer.target;
  outputs.source_mesh = *source_mesh ? &**source_mesh : nullptr;
  outputs.target_mesh = *target_mesh ? &**target_mesh : nullptr;
  return WriteTransferOutputs(outputs, *channel, carried->channels[0]);
}

std::string Extension(const std::filesystem::path& path) {
  return absl::AsciiStrToLower(path.extension().string());
}

// The meshes the outputs need are named on the command line: a usage error otherwise,
// found before anything is sent.
absl::Status CheckMeshFlags(const ParsedFlags& flags, const TransferFlags& transfer) {
  if (Extension(transfer.outputs.out) != ".csv" && !flags.Has("target-mesh")) {
    return absl::InvalidArgumentError(
        "a .ply or .obj --out is the target mesh: give its file with --target-mesh");
  }
  if (!transfer.outputs.picture) return absl::OkStatus();
  if (!flags.Has("target-mesh"))
    return absl::InvalidArgumentError("--picture needs --target-mesh");
  if (!flags.Has("source-mesh") && Extension(transfer.attribute) == ".csv")
    return absl::InvalidArgumentError(
        "--picture with a CSV attribute needs --source-mesh");
  return absl::OkStatus();
}

int Run(const RemoteCommand& command, RemoteClient& client, const ParsedFlags& flags) {
  const absl::StatusOr<TransferFlags> transfer = ReadTransferFlags(flags);
  if (!transfer.ok()) return RemoteUsageError(command, transfer.status().message());
  if (absl::Status s = CheckMeshFlags(flags, *transfer); !s.ok())
    return RemoteUsageError(command, s.message());
  const absl::Status status = Transfer(client, flags, *transfer);
  return status.ok() ? 0 : RemoteFailure(command, status);
}

}  // namespace

const RemoteCommand& RemoteTransferCommand() {
  static const RemoteCommand kCommand = {
      "transfer",
      "carry a per-vertex attribute (colours, UVs, values) to another shape",
      kHelp,
      {{"collection", true},
       {"version", true},
       {"source", true},
       {"target", true},
       {"attribute", true},
       {"kind", true},
       {"out", true},
       {"picture", true},
       {"source-mesh", true},
       {"target-mesh", true}},
      {"collection"},
      &Run};
  return kCommand;
}

}  // namespace cmaps::cli::remote
