// Shared error and usage output of the subcommands.
#include <cstdio>

#include "commands.h"

namespace cmaps::cli {

int UsageError(const char* command, const std::string& message, const char* help) {
  std::fprintf(stderr, "cmaps %s: %s\n\n%s", command, message.c_str(), help);
  return kExitUsage;
}

int Failure(const char* command, absl::string_view message) {
  std::fprintf(stderr, "cmaps %s: error: %.*s\n", command,
               static_cast<int>(message.size()), message.data());
  return kExitFailure;
}

}  // namespace cmaps::cli
