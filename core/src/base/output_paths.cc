#include "cmaps/base/output_paths.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <optional>
#include <system_error>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/atomic_file.h"
#include "cmaps/base/file_error.h"

namespace cmaps {
namespace {

struct FileId {
  dev_t device;
  ino_t inode;
  bool operator==(const FileId& other) const {
    return device == other.device && inode == other.inode;
  }
};

// The file `path` names after following links, if it exists.
std::optional<FileId> IdOf(const std::filesystem::path& path) {
  struct stat info = {};
  if (::stat(path.c_str(), &info) != 0) return std::nullopt;
  return FileId{info.st_dev, info.st_ino};
}

const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string Named(const NamedPath& file) {
  return absl::StrCat(file.role, " ", file.path.string());
}

// One output, resolved: the file a write replaces, and where it is.
struct ResolvedOutput {
  std::filesystem::path target;    // links followed
  std::filesystem::path location;  // the target's folder made canonical, plus its name
  std::optional<FileId> id;        // when it exists
};

// Creating (and removing) the temporary the write will use proves the folder accepts
// a new file: existence, permissions, a read-only mount, an exhausted inode table.
absl::Status ProbeFolder(const NamedPath& output, const std::filesystem::path& target) {
  const std::filesystem::path probe = TemporaryPathFor(target);
  const int fd =
      ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) {
    const int error = errno;
    DiscardTemporaryFile(probe);
    return FileError(absl::StrCat("create a file in the folder of ", output.role),
                     output.path.string(), error);
  }
  ::close(fd);
  DiscardTemporaryFile(probe);
  return absl::OkStatus();
}

absl::StatusOr<ResolvedOutput> CheckOne(const NamedPath& output) {
  if (output.path.empty() || !output.path.has_filename()) {
    return absl::InvalidArgumentError(
        absl::StrCat(Named(output), ": names no file (empty, or ends with '/')"));
  }
  absl::StatusOr<std::filesystem::path> target = ResolveOutputLinks(output.path);
  if (!target.ok()) {
    return absl::Status(target.status().code(),
                        absl::StrCat(output.role, " ", target.status().message()));
  }
  struct stat info = {};
  if (::lstat(target->c_str(), &info) == 0 && !S_ISREG(info.st_mode)) {
    return absl::InvalidArgumentError(
        absl::StrCat(Named(output), ": is ", KindOf(info.st_mode),
                     *target != output.path
                         ? absl::StrCat(" (through the link to ", target->string(), ")")
                         : "",
                     "; an output must be a regular file or not exist yet"));
  }
  const std::filesystem::path folder =
      target->has_parent_path() ? target->parent_path() : std::filesystem::path(".");
  struct stat folder_info = {};
  if (::stat(folder.c_str(), &folder_info) != 0) {
    return FileError(
        absl::StrCat("use the folder ", folder.string(), " of ", output.role),
        output.path.string(), errno);
  }
  if (!S_ISDIR(folder_info.st_mode)) {
    return absl::InvalidArgumentError(
        absl::StrCat(Named(output), ": ", folder.string(), " is not a folder"));
  }
  if (absl::Status probe = ProbeFolder(output, *target); !probe.ok()) return probe;
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::canonical(folder, error);
  ResolvedOutput resolved;
  resolved.location = (error ? folder : canonical) / target->filename();
  resolved.target = *std::move(target);
  resolved.id = IdOf(resolved.target);
  return resolved;
}

}  // namespace

absl::Status CheckOutputPaths(std::span<const NamedPath> outputs,
                              std::span<const NamedPath> inputs) {
  std::vector<std::pair<const NamedPath*, FileId>> input_ids;
  for (const NamedPath& input : inputs) {
    if (const std::optional<FileId> id = IdOf(input.path))
      input_ids.emplace_back(&input, *id);
  }
  std::vector<ResolvedOutput> resolved;
  for (size_t o = 0; o < outputs.size(); ++o) {
    absl::StatusOr<ResolvedOutput> checked = CheckOne(outputs[o]);
    if (!checked.ok()) return checked.status();
    for (const auto& [input, id] : input_ids) {
      if (checked->id == id) {
        return absl::InvalidArgumentError(absl::StrCat(
            Named(outputs[o]), ": is the same file as the input ", input->path.string(),
            " (", input->role, "); an output never replaces an input"));
      }
    }
    for (size_t p = 0; p < resolved.size(); ++p) {
      if (resolved[p].location == checked->location ||
          (checked->id && checked->id == resolved[p].id)) {
        return absl::InvalidArgumentError(
            absl::StrCat(Named(outputs[o]), ": is the same file as ", Named(outputs[p]),
                         "; every output needs a file of its own"));
      }
    }
    resolved.push_back(*std::move(checked));
  }
  return absl::OkStatus();
}

}  // namespace cmaps
