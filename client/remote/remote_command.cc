#include "remote/remote_command.h"

#include <cstdio>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace cmaps::cli::remote {

int RemoteUsageError(const RemoteCommand& command, absl::string_view message) {
  std::fprintf(stderr, "cmaps %.*s: %.*s\n\n%.*s", static_cast<int>(command.name.size()),
               command.name.data(), static_cast<int>(message.size()), message.data(),
               static_cast<int>(command.help.size()), command.help.data());
  return 2;
}

int RemoteFailure(const RemoteCommand& command, const absl::Status& status) {
  std::fprintf(stderr, "cmaps %.*s: error: %.*s\n", static_cast<int>(command.name.size()),
               command.name.data(), static_cast<int>(status.message().size()),
               status.message().data());
  return 1;
}

absl::StatusOr<v1::CollectionRef> CollectionRefFromFlags(const ParsedFlags& flags) {
  v1::CollectionRef ref;
  ref.set_collection(flags.Get("collection").value_or(""));
  if (const std::optional<std::string> text = flags.Get("version")) {
    uint64_t version = 0;
    if (!absl::SimpleAtoi(*text, &version) || version == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("--version must be a positive integer, got '", *text, "'"));
    }
    ref.set_version(version);
  }
  return ref;
}

absl::StatusOr<const v1::ShapeInfo*> FindShape(const v1::CollectionInfo& info,
                                               const std::string& name) {
  for (const v1::ShapeInfo& shape : info.shapes()) {
    if (shape.name() == name) return &shape;
  }
  return absl::NotFoundError(absl::StrCat("unknown shape '", name, "'"));
}

}  // namespace cmaps::cli::remote
