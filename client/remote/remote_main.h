// The remote mode of the `cmaps` tool: `cmaps --server HOST:PORT [--token-file F]
// <command> [flags]` runs build, export, stats, lookup or transfer against a
// cmaps-server over the cmaps.v1 contract (proto/cmaps/v1) instead of in-process.
#ifndef CMAPS_CLIENT_REMOTE_REMOTE_MAIN_H_
#define CMAPS_CLIENT_REMOTE_REMOTE_MAIN_H_

#include <string>
#include <vector>

namespace cmaps::cli::remote {

// True when the command line (without the program name) starts with a remote-mode
// flag (--server or --token-file), so main() hands it to RunRemote.
bool IsRemoteCommandLine(const std::vector<std::string>& args);

// The exit status: 0 success, 1 failure (the message names the gRPC code), 2 usage.
int RunRemote(const std::vector<std::string>& args);

}  // namespace cmaps::cli::remote

#endif  // CMAPS_CLIENT_REMOTE_REMOTE_MAIN_H_
