// `cmaps transfer`: reads the source's attribute, makes phi_ji dense (the spectra of
// the two shapes, then DenseNetworkMap, as `cmaps export --level vertices` does) and
// gathers the attribute through it (cmaps/transfer/attributes.h).
#include <cstdio>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/output_paths.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/dense_maps.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/store/snapshot_file.h"
#include "cmaps/transfer/attributes.h"
#include "command_line.h"
#include "commands.h"
#include "stderr_progress.h"
#include "transfer/attribute_readers.h"
#include "transfer/transfer_flags.h"
#include "transfer/transfer_outputs.h"

namespace cmaps::cli {

const char kTransferHelp[] =
    R"(usage: cmaps transfer --network FILE --source SHAPE --target SHAPE
                      --attribute FILE [--kind KIND] --out FILE [--picture FILE]

Carries a per-vertex attribute of the source shape to the target shape through the
dense vertex map phi_ji (target -> source, as `cmaps export --level vertices` makes
it): target vertex v takes the value of source vertex phi_ji(v). Every kind is carried
by the mapped vertex, so every output value is one the source really has (labels and
UVs must be; colours are not blurred).

  --attribute FILE   .ply: its vertex colours (red, green, blue); .obj: its texture
                     coordinates (one vt per vertex; a vertex on a texture seam, with
                     two UVs, is refused); .csv: rows vertex,value[,value...] for every
                     source vertex (0-based ids of the source's mesh file)
  --kind KIND        for a CSV: scalar, vector, color, uv or label (default: from the
                     header red,green,blue / u,v / label, else scalar for one value
                     column and vector for more)
  --out FILE         .ply: the target mesh with the attribute (vertex colours, and the
                     values as properties of their own); .obj: the target mesh with
                     the UVs (UVs only); .csv: vertex,value... rows of the target
  --picture FILE     .svg or .png: source and target side by side, coloured by the
                     attribute (colours; UVs as a tinted checkerboard; values on a
                     colour ramp shared by both)

Exit status: 0 success, 1 bad input or failed work, 2 usage error.
)";

namespace {

// phi_ji on every vertex of the target, as `cmaps export --level vertices` makes it:
// from the snapshot's dense-map data, computed for the two shapes when the snapshot
// was written without it.
absl::StatusOr<std::vector<int>> TargetToSource(const BuiltCollection& collection, int i,
                                                int j) {
  if (i == j || collection.dense_data) return DenseNetworkMap(collection, j, i);
  StderrProgress progress;
  const std::vector<int> shapes = {i, j};
  CMAPS_ASSIGN_OR_RETURN(
      const CollectionDenseData data,
      ComputeCollectionDenseData(collection, shapes, DenseMapsOptions{}, progress));
  return DenseNetworkMap(collection, data, j, i);
}

// --out and --picture against each other and the input files, before any work.
absl::Status CheckTransferPaths(const std::string& network, const TransferFlags& flags) {
  std::vector<NamedPath> outputs = {{"--out", flags.outputs.out}};
  if (flags.outputs.picture) outputs.push_back({"--picture", *flags.outputs.picture});
  const NamedPath inputs[] = {{"--network", network}, {"--attribute", flags.attribute}};
  return ::cmaps::CheckOutputPaths(outputs, inputs);
}

absl::Status Transfer(const std::string& network, const TransferFlags& flags) {
  CMAPS_RETURN_IF_ERROR(CheckTransferPaths(network, flags));
  CMAPS_ASSIGN_OR_RETURN(const SnapshotFile file, SnapshotFile::Read(network));
  CMAPS_ASSIGN_OR_RETURN(const BuiltCollection collection, FromSnapshot(file));
  if (!collection.maps) {
    return absl::FailedPreconditionError(
        "the snapshot holds no network (the build stopped after preprocessing)");
  }
  const int i = collection.FindShape(flags.source);
  const int j = collection.FindShape(flags.target);
  if (i < 0 || j < 0) {
    return absl::NotFoundError(
        absl::StrCat("unknown shape '", i < 0 ? flags.source : flags.target, "'"));
  }
  const Shape& source = collection.shapes[i];
  const Shape& target = collection.shapes[j];
  CMAPS_ASSIGN_OR_RETURN(const AttributeChannel channel,
                         ReadSourceAttribute(flags.attribute, source.mesh.num_vertices(),
                                             flags.kind, /*mesh=*/nullptr));
  CMAPS_ASSIGN_OR_RETURN(const std::vector<int> phi_ji, TargetToSource(collection, i, j));
  CMAPS_ASSIGN_OR_RETURN(
      const std::vector<AttributeChannel> carried,
      TransferAttributes(std::span<const AttributeChannel>(&channel, 1),
                         source.mesh.num_vertices(), phi_ji));
  TransferOutputs outputs = flags.outputs;
  outputs.source_name = source.name;
  outputs.target_name = target.name;
  outputs.source_mesh = &source.mesh;
  outputs.target_mesh = &target.mesh;
  return WriteTransferOutputs(outputs, channel, carried[0]);
}

}  // namespace

int RunTransfer(const Command& command, const ParsedFlags& flags) {
  const absl::StatusOr<TransferFlags> transfer = ReadTransferFlags(flags);
  if (!transfer.ok()) return UsageError(command, transfer.status().message());
  const absl::Status status = Transfer(*flags.Get("network"), *transfer);
  return status.ok() ? kExitOk : Failure(command, status.message());
}

}  // namespace cmaps::cli
