#include "remote/remote_main.h"

#include <cstdint>
#include <cstdio>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/input_file.h"
#include "remote/remote_command.h"

namespace cmaps::cli::remote {
namespace {

constexpr uint64_t kMaxTokenFileBytes = 64 << 10;
constexpr uint64_t kMaxPemBytes = 1 << 20;

constexpr char kRemoteUsage[] =
    R"(usage: cmaps --server HOST:PORT [--token-file FILE] [--tls-ca FILE | --tls]
             <command> [flags]

Runs a command against a cmaps-server (the cmaps.v1 contract, proto/cmaps/v1) instead
of in-process. Collections live on the server and are named (--collection NAME, the
current version unless --version N pins one) where the in-process commands name a
snapshot file; outputs and exit status are those of the in-process commands.

  --server HOST:PORT   the server's address (e.g. 127.0.0.1:50051; plaintext gRPC
                       unless --tls-ca or --tls is given)
  --token-file FILE    a file holding the bearer token the server was started with
                       (sent as "authorization: Bearer <token>")
  --tls-ca FILE        TLS, trusting the PEM certificate(s) in FILE (the CA that signed
                       the server's --tls-cert, or that certificate itself)
  --tls                TLS, trusting the system's certificate authorities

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
  std::string tls_ca_file;
  bool tls = false;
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
    } else if (name == "--server" || name == "--token-file" || name == "--tls-ca") {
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
    } else if (name == "--tls-ca") {
      flags->tls_ca_file = value;
      flags->tls = true;
    } else if (name == "--tls" && eq == std::string::npos) {
      flags->tls = true;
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

// The channel's credentials: plaintext, or TLS trusting --tls-ca (else the system's
// authorities).
absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> Credentials(
    const GlobalFlags& global) {
  if (!global.tls) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions ssl;
  if (!global.tls_ca_file.empty()) {
    absl::StatusOr<std::string> pem = ReadInputFile(
        global.tls_ca_file, absl::StrCat("--tls-ca ", global.tls_ca_file), kMaxPemBytes);
    if (!pem.ok()) return pem.status();
    if (pem->find("-----BEGIN CERTIFICATE-----") == std::string::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat("--tls-ca ", global.tls_ca_file, " holds no PEM certificate"));
    }
    ssl.pem_root_certs = *std::move(pem);
  }
  return grpc::SslCredentials(ssl);
}

absl::StatusOr<std::string> ReadToken(const std::string& path) {
  if (path.empty()) return std::string();
  // A FIFO or a device is refused by the open itself (base/input_file.h).
  absl::StatusOr<std::string> text =
      ReadInputFile(path, absl::StrCat("--token-file ", path), kMaxTokenFileBytes);
  if (!text.ok()) return text.status();
  const std::string token(absl::StripAsciiWhitespace(*text));
  if (token.empty())
    return absl::InvalidArgumentError(absl::StrCat("--token-file ", path, " is empty"));
  return token;
}

int RunCommand(const RemoteCommand& command, const GlobalFlags& global,
               const std::vector<std::string>& args) {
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
  const absl::StatusOr<std::string> token = ReadToken(global.token_file);
  if (!token.ok()) return RemoteFailure(command, token.status());
  absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      Credentials(global);
  if (!credentials.ok()) return RemoteFailure(command, credentials.status());
  RemoteClient client(global.server, *token, *std::move(credentials));
  return command.run(command, client, *flags);
}

}  // namespace

bool IsRemoteCommandLine(const std::vector<std::string>& args) {
  if (args.empty()) return false;
  const std::string& first = args[0];
  return first == "--server" || first.rfind("--server=", 0) == 0 ||
         first == "--token-file" || first.rfind("--token-file=", 0) == 0 ||
         first == "--tls-ca" || first.rfind("--tls-ca=", 0) == 0 || first == "--tls";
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
    if (command->name == name) return RunCommand(*command, global, rest);
  }
  return UsageError(absl::StrCat("unknown remote command '", name, "'"));
}

}  // namespace cmaps::cli::remote
