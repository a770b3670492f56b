#include "collection_store.h"

#include <system_error>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "cmaps/base/status_macros.h"

namespace cmaps::server {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kVersionPrefix = "v";
constexpr std::string_view kVersionSuffix = ".cmaps";

absl::Status IoError(absl::string_view what, const fs::path& path,
                     const std::error_code& error) {
  return absl::UnavailableError(
      absl::StrCat("cannot ", what, " ", path.string(), ": ", error.message()));
}

// The version of a file named v<digits>.cmaps, or 0.
uint64_t VersionOfFile(const std::string& file_name) {
  if (file_name.size() <= kVersionPrefix.size() + kVersionSuffix.size() ||
      !file_name.starts_with(kVersionPrefix) || !file_name.ends_with(kVersionSuffix)) {
    return 0;
  }
  const std::string digits =
      file_name.substr(kVersionPrefix.size(),
                       file_name.size() - kVersionPrefix.size() - kVersionSuffix.size());
  if (digits.find_first_not_of("0123456789") != std::string::npos) return 0;
  uint64_t version = 0;
  return absl::SimpleAtoi(digits, &version) ? version : 0;
}

// Temporaries of the atomic writer are named FILE.tmp-<pid> (base/atomic_file.h).
bool IsTemporary(const std::string& file_name) {
  return file_name.find(".tmp-") != std::string::npos;
}

absl::Status RemoveTemporaries(const fs::path& dir) {
  std::error_code error;
  if (!fs::exists(dir, error)) return absl::OkStatus();
  for (auto it = fs::recursive_directory_iterator(dir, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    if (it->is_regular_file() && IsTemporary(it->path().filename().string())) {
      fs::remove(it->path(), error);
      if (error) return IoError("remove", it->path(), error);
    }
  }
  if (error) return IoError("list", dir, error);
  return absl::OkStatus();
}

}  // namespace

bool IsValidCollectionName(absl::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  const auto lower_or_digit = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
  };
  if (!lower_or_digit(name[0])) return false;
  for (const char c : name) {
    if (!lower_or_digit(c) && c != '_' && c != '-') return false;
  }
  return true;
}

absl::Status CheckCollectionName(absl::string_view name, absl::string_view field) {
  if (IsValidCollectionName(name)) return absl::OkStatus();
  std::string shown(name.substr(0, 80));
  for (char& c : shown) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return absl::InvalidArgumentError(absl::StrCat(
      field, ": '", shown, "' is not a collection name ([a-z0-9][a-z0-9_-]{0,63})"));
}

absl::Status CollectionStore::Prepare() const {
  for (const fs::path& dir : {collections_dir(), jobs_dir()}) {
    std::error_code error;
    fs::create_directories(dir, error);
    if (error) return IoError("create", dir, error);
    CMAPS_RETURN_IF_ERROR(RemoveTemporaries(dir));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::map<std::string, std::vector<uint64_t>>> CollectionStore::List()
    const {
  std::map<std::string, std::vector<uint64_t>> versions;
  std::error_code error;
  for (auto dir = fs::directory_iterator(collections_dir(), error);
       !error && dir != fs::directory_iterator(); dir.increment(error)) {
    const std::string name = dir->path().filename().string();
    if (!dir->is_directory() || !IsValidCollectionName(name)) continue;
    std::vector<uint64_t>& list = versions[name];
    for (auto file = fs::directory_iterator(dir->path(), error);
         !error && file != fs::directory_iterator(); file.increment(error)) {
      const uint64_t version = VersionOfFile(file->path().filename().string());
      if (version > 0 && file->is_regular_file()) list.push_back(version);
    }
    std::sort(list.begin(), list.end());
    if (list.empty()) versions.erase(name);
  }
  if (error) return IoError("list", collections_dir(), error);
  return versions;
}

fs::path CollectionStore::VersionPath(absl::string_view name, uint64_t version) const {
  return collections_dir() / std::string(name) /
         absl::StrFormat("%s%08d%s", std::string(kVersionPrefix), version,
                         std::string(kVersionSuffix));
}

absl::Status CollectionStore::WriteVersion(absl::string_view name, uint64_t version,
                                           const SnapshotFile& snapshot) const {
  const fs::path path = VersionPath(name, version);
  std::error_code error;
  fs::create_directories(path.parent_path(), error);
  if (error) return IoError("create", path.parent_path(), error);
  return snapshot.WriteAtomically(path);
}

absl::Status CollectionStore::RemoveVersion(absl::string_view name,
                                            uint64_t version) const {
  const fs::path path = VersionPath(name, version);
  std::error_code error;
  fs::remove(path, error);
  if (error) return IoError("remove", path, error);
  return absl::OkStatus();
}

absl::Status CollectionStore::RemoveCollectionIfEmpty(absl::string_view name) const {
  const fs::path dir = collections_dir() / std::string(name);
  std::error_code error;
  if (fs::is_empty(dir, error) && !error) fs::remove(dir, error);
  if (error) return IoError("remove", dir, error);
  return absl::OkStatus();
}

}  // namespace cmaps::server
