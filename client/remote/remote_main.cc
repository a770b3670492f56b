#include "remote/remote_main.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/file_error.h"
#include "remote/remote_command.h"

namespace cmaps::cli::remote {
namespace {

constexpr char kRemoteUsage[] =
    R"(usage: cmaps --server HOST:PORT [--token-file FILE] <command> [flags]

Runs a command against a cmaps-server (the cmaps.v1 contract, proto/cmaps/v1) instead
of in-process. Collections live on the server and are named (--collection NAME, the
current version unless --version N pins one) where the in-process commands name a
snapshot file; outputs and exit status are those of the in-process commands.

  --server HOST:PORT   the server's address (plain gRPC, e.g. 127.0.0.1:50051)
  --token-file FILE    a file holding the bearer token the server was started with
                       (sent as "authorization: Bearer <token>")

commands:
)";

const std::vector<const RemoteCommand*>& Commands() {
  static const std::vector<const RemoteCommand*> kCommands = {
      &RemoteBuildCommand(), &RemoteExportCommand(), &RemoteStatsCommand(),
      &RemoteLookupCommand(), &RemoteTransferCommand()};
  return kCommands;
}

std::string Usage() {
  std::string usage = kRemoteUsage;
  for (const RemoteCommand* command : Commands())
    absl::StrAppend(&usage, "  ", command->name,
                    std::string(10 - command->name.size(), ' '), command->summary, "\n");
  absl::StrAppend(&usage,
                  "\n`cmaps --server A <command> --help` shows a command's flags.\n"
                  "Exit status: 0 success, 1 failure (naming the gRPC code), 2 usage.\n");
  return usage;
}

int UsageError(const std::string& message) {
  std::fprintf(stderr, "cmaps: %s\n\n%s", message.c_str(), Usage().c_str());
  return 2;
}

struct GlobalFlags {
  std::string server;
  std::string token_file;
  size_t next = 0;  // index of the command name
};

// Reads the flags before the command name; false on a usage error (printed).
bool ParseGlobalFlags(const std::vector<std::string>& args, GlobalFlags* flags) {
  size_t k = 0;
  for (; k < args.size() && args[k].rfind("--", 0) == 0; ++k) {
    std::string name = args[k], value;
    const size_t eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    } else if (name == "--server" || name == "--token-file") {
      if (k + 1 >= args.size()) {
        UsageError(name + " needs a value");
        return false;
      }
      value = args[++k];
    }
    if (name == "--server") {
      flags->server = value;
    } else if (name == "--token-file") {
      flags->token_file = value;
    } else {
      UsageError("unknown flag " + name + " before the command");
      return false;
    }
  }
  flags->next = k;
  if (flags->server.empty()) {
    UsageError("--server HOST:PORT is required");
    return false;
  }
  return true;
}

absl::StatusOr<std::string> ReadToken(const std::string& path) {
  if (path.empty()) return std::string();
  std::ifstream in(path);
  if (!in) return OpenError(path, absl::StrCat("--token-file ", path));
  std::stringstream text;
  text << in.rdbuf();
  const std::string token(absl::StripAsciiWhitespace(text.str()));
  if (token.empty())
    return absl::InvalidArgumentError(absl::StrCat("--token-file ", path, " is empty"));
  return token;
}

int RunCommand(const RemoteCommand& command, const std::string& server,
               const std::string& token_file, const std::vector<std::string>& args) {
  std::vector<FlagSpec> specs = command.flags;
  specs.push_back({"help", false});
  const absl::StatusOr<ParsedFlags> flags = ParseFlags(args, specs);
  if (!flags.ok()) return RemoteUsageError(command, flags.status().message());
  if (flags->Has("help")) {
    std::fwrite(command.help.data(), 1, command.help.size(), stdout);
    return 0;
  }
  for (const std::string& required : command.required) {
    if (!flags->Has(required))
      return RemoteUsageError(command, absl::StrCat("--", required, " is required"));
  }
  if (const absl::StatusOr<v1::CollectionRef> ref = CollectionRefFromFlags(*flags);
      !ref.ok()) {
    return RemoteUsageError(command, ref.status().message());
  }
  const absl::StatusOr<std::string> token = ReadToken(token_file);
  if (!token.ok()) return RemoteFailure(command, token.status());
  RemoteClient client(server, *token);
  return command.run(command, client, *flags);
}

}  // namespace

bool IsRemoteCommandLine(const std::vector<std::string>& args) {
  if (args.empty()) return false;
  const std::string& first = args[0];
  return first == "--server" || first.rfind("--server=", 0) == 0 ||
         first == "--token-file" || first.rfind("--token-file=", 0) == 0;
}

int RunRemote(const std::vector<std::string>& args) {
  GlobalFlags global;
  if (!ParseGlobalFlags(args, &global)) return 2;
  if (global.next >= args.size()) return UsageError("no command given");
  const std::string& name = args[global.next];
  if (name == "help") {
    std::fputs(Usage().c_str(), stdout);
    return 0;
  }
  const std::vector<std::string> rest(args.begin() + global.next + 1, args.end());
  for (const RemoteCommand* command : Commands()) {
    if (command->name == name)
      return RunCommand(*command, global.server, global.token_file, rest);
  }
  return UsageError(absl::StrCat("unknown remote command '", name, "'"));
}

}  // namespace cmaps::cli::remote
