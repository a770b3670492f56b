// The remote commands of `cmaps --server ADDR [--token-file F] <command> ...`: one
// table entry per command (remote_main.cc dispatches), one file per command. Remote
// commands name a collection on the server (--collection NAME, optionally --version N)
// where the in-process ones name a snapshot file, and print the same output.
#ifndef CMAPS_CLIENT_REMOTE_REMOTE_COMMAND_H_
#define CMAPS_CLIENT_REMOTE_REMOTE_COMMAND_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "cmaps/v1/common.pb.h"
#include "command_line.h"
#include "remote/remote_client.h"

namespace cmaps::cli::remote {

struct RemoteCommand;

// Runs a command once its flags parsed and its required flags are present; returns
// the exit status (0 ok, 1 failure, 2 usage).
using RemoteRun = int (*)(const RemoteCommand& command, RemoteClient& client,
                          const ParsedFlags& flags);

struct RemoteCommand {
  absl::string_view name;
  absl::string_view summary;          // one line, in the remote usage
  absl::string_view help;             // `cmaps --server A <name> --help`
  std::vector<FlagSpec> flags;        // --help is accepted besides these
  std::vector<std::string> required;  // flags that must be given
  RemoteRun run;
};

const RemoteCommand& RemoteBuildCommand();
const RemoteCommand& RemoteExportCommand();
const RemoteCommand& RemoteStatsCommand();
const RemoteCommand& RemoteLookupCommand();
const RemoteCommand& RemoteTransferCommand();

// "cmaps <command>: <message>", a blank line and the command's help on stderr;
// returns 2.
int RemoteUsageError(const RemoteCommand& command, absl::string_view message);
// "cmaps <command>: error: <message>" on stderr; returns 1.
int RemoteFailure(const RemoteCommand& command, const absl::Status& status);

// --collection and --version as a CollectionRef (--version: a positive integer, else
// InvalidArgument, a usage error).
absl::StatusOr<v1::CollectionRef> CollectionRefFromFlags(const ParsedFlags& flags);

// The shape of `info` named `name`, or NotFound "unknown shape '<name>'" (the message
// of the in-process commands).
absl::StatusOr<const v1::ShapeInfo*> FindShape(const v1::CollectionInfo& info,
                                               const std::string& name);

}  // namespace cmaps::cli::remote

#endif  // CMAPS_CLIENT_REMOTE_REMOTE_COMMAND_H_
