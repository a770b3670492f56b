#include "transfer/transfer_flags.h"

#include "absl/strings/str_cat.h"
#include "transfer/attribute_readers.h"

namespace cmaps::cli {

absl::StatusOr<TransferFlags> ReadTransferFlags(const ParsedFlags& flags) {
  for (const char* required : {"source", "target", "attribute", "out"}) {
    if (!flags.Has(required))
      return absl::InvalidArgumentError(absl::StrCat("--", required, " is required"));
  }
  TransferFlags result;
  result.source = *flags.Get("source");
  result.target = *flags.Get("target");
  result.attribute = *flags.Get("attribute");
  if (const std::optional<std::string> name = flags.Get("kind")) {
    absl::StatusOr<AttributeKind> kind = ParseAttributeKind(*name);
    if (!kind.ok()) return kind.status();
    result.kind = *kind;
  }
  result.outputs.out = *flags.Get("out");
  if (const std::optional<std::string> picture = flags.Get("picture"))
    result.outputs.picture = *picture;
  if (absl::Status s = CheckOutputPaths(result.outputs); !s.ok()) return s;
  return result;
}

}  // namespace cmaps::cli
