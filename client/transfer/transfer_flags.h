// The flags the local and the remote `cmaps transfer` share, read in one place.
#ifndef CMAPS_CLIENT_TRANSFER_TRANSFER_FLAGS_H_
#define CMAPS_CLIENT_TRANSFER_TRANSFER_FLAGS_H_

#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "cmaps/transfer/attributes.h"
#include "command_line.h"
#include "transfer/transfer_outputs.h"

namespace cmaps::cli {

struct TransferFlags {
  std::string source, target;         // shape names
  std::string attribute;              // the source attribute's file
  std::optional<AttributeKind> kind;  // --kind (CSV only)
  TransferOutputs outputs;            // --out and --picture (no meshes yet)
};

// --source, --target, --attribute and --out are required. Every error is a usage
// error (InvalidArgument).
absl::StatusOr<TransferFlags> ReadTransferFlags(const ParsedFlags& flags);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_TRANSFER_TRANSFER_FLAGS_H_
