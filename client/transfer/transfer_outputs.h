// What `cmaps transfer` writes once the attribute is on the target, the same for the
// local and the remote command (so their files are equal byte for byte): the target
// attribute (attribute_writers.h) and optionally the picture (picture.h). Source and
// target share the colour scale of the source's values.
#ifndef CMAPS_CLIENT_TRANSFER_TRANSFER_OUTPUTS_H_
#define CMAPS_CLIENT_TRANSFER_TRANSFER_OUTPUTS_H_

#include <filesystem>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "cmaps/mesh/triangle_mesh.h"
#include "cmaps/transfer/attributes.h"

namespace cmaps::cli {

struct TransferOutputs {
  std::filesystem::path out;                     // .csv, .ply or .obj
  std::optional<std::filesystem::path> picture;  // .svg or .png
  std::string source_name, target_name;          // shape names, for the picture
  const TriangleMesh* source_mesh = nullptr;     // null: unknown (no picture)
  const TriangleMesh* target_mesh = nullptr;     // null: unknown (CSV output only)
};

// InvalidArgument when --out or --picture has an extension that cannot be written:
// checked before any work.
absl::Status CheckOutputPaths(const TransferOutputs& outputs);

// Writes the outputs and prints one "wrote ..." line per file on stdout.
absl::Status WriteTransferOutputs(const TransferOutputs& outputs,
                                  const AttributeChannel& source,
                                  const AttributeChannel& target);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_TRANSFER_TRANSFER_OUTPUTS_H_
