#include "pipeline/internal/work_dir.h"

#include <system_error>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "cmaps/base/status_macros.h"

namespace cmaps::pipeline_internal {
namespace {

constexpr char kManifestTag[] = "MANI";
constexpr char kDoneTag[] = "DONE";

// The first line where `a` and `b` differ, for the error message.
std::string FirstDifference(absl::string_view a, absl::string_view b) {
  const std::vector<absl::string_view> la = absl::StrSplit(a, '\n');
  const std::vector<absl::string_view> lb = absl::StrSplit(b, '\n');
  for (size_t k = 0; k < std::max(la.size(), lb.size()); ++k) {
    const absl::string_view x = k < la.size() ? la[k] : "";
    const absl::string_view y = k < lb.size() ? lb[k] : "";
    if (x != y) return absl::StrCat("'", x, "' there, '", y, "' now");
  }
  return "";
}

}  // namespace

absl::Status WorkDir::Open(absl::string_view fingerprint) const {
  std::error_code error;
  std::filesystem::create_directories(root_, error);
  if (error) {
    return absl::PermissionDeniedError(absl::StrCat(
        "cannot create work directory ", root_.string(), ": ", error.message()));
  }
  const std::filesystem::path manifest = root_ / "manifest.cmaps";
  absl::StatusOr<SnapshotFile> existing = SnapshotFile::Read(manifest);
  if (existing.ok()) {
    const std::string there = SectionOrEmpty(*existing, kManifestTag);
    if (there != fingerprint) {
      return absl::FailedPreconditionError(absl::StrCat(
          "work directory ", root_.string(), " holds another build (",
          FirstDifference(there, fingerprint), "); use a new directory or remove it"));
    }
    return absl::OkStatus();
  }
  if (!absl::IsNotFound(existing.status())) return existing.status();
  SnapshotFile file;
  file.SetSection(kManifestTag, std::string(fingerprint));  // NOLINT
  return file.WriteAtomically(manifest);
}

std::filesystem::path WorkDir::RecordPath(absl::string_view stage,
                                          absl::string_view item) const {
  return root_ / std::string(stage) / absl::StrCat(item, ".cmaps");
}

absl::Status WorkDir::Write(absl::string_view stage, absl::string_view item,
                            const SnapshotFile& record) const {
  std::error_code error;
  std::filesystem::create_directories(root_ / std::string(stage), error);
  if (error) {
    return absl::PermissionDeniedError(absl::StrCat(
        "cannot create ", (root_ / std::string(stage)).string(), ": ", error.message()));
  }
  return record.WriteAtomically(RecordPath(stage, item));
}

absl::StatusOr<SnapshotFile> WorkDir::Read(absl::string_view stage,
                                           absl::string_view item) const {
  const std::filesystem::path path = RecordPath(stage, item);
  absl::StatusOr<SnapshotFile> file = SnapshotFile::Read(path);
  if (!file.ok()) {
    return absl::Status(file.status().code(),
                        absl::StrCat(path.string(), ": ", file.status().message()));
  }
  return file;
}

bool WorkDir::Has(absl::string_view stage, absl::string_view item) const {
  return Read(stage, item).ok();
}

bool WorkDir::Exists(absl::string_view stage, absl::string_view item) const {
  std::error_code error;
  return std::filesystem::is_regular_file(RecordPath(stage, item), error);
}

absl::StatusOr<bool> WorkDir::MarkDoneIfComplete(
    absl::string_view stage, const std::vector<std::string>& items) const {
  std::string listing;
  for (const std::string& item : items) {
    std::error_code error;
    const uintmax_t size = std::filesystem::file_size(RecordPath(stage, item), error);
    if (error) return false;
    absl::StrAppend(&listing, item, " ", size, "\n");
  }
  SnapshotFile done;
  done.SetSection(kDoneTag, std::move(listing));
  CMAPS_RETURN_IF_ERROR(done.WriteAtomically(root_ / absl::StrCat(stage, ".done")));
  return true;
}

bool WorkDir::IsDone(absl::string_view stage) const {
  const absl::StatusOr<SnapshotFile> done =
      SnapshotFile::Read(root_ / absl::StrCat(stage, ".done"));
  if (!done.ok()) return false;
  for (const absl::string_view line :
       absl::StrSplit(SectionOrEmpty(*done, kDoneTag), '\n', absl::SkipEmpty())) {
    const std::vector<absl::string_view> fields = absl::StrSplit(line, ' ');
    uint64_t size = 0;
    if (fields.size() != 2 || !absl::SimpleAtoi(fields[1], &size)) return false;
    std::error_code error;
    if (std::filesystem::file_size(RecordPath(stage, fields[0]), error) != size ||
        error) {
      return false;
    }
  }
  return true;
}

const std::string& SectionOrEmpty(const SnapshotFile& record, absl::string_view tag) {
  static const std::string* const kEmpty = new std::string();
  const std::string* section =
      record.FindSection(std::string_view(tag.data(), tag.size()));
  return section != nullptr ? *section : *kEmpty;
}

}  // namespace cmaps::pipeline_internal
