// The files of a staged build's work directory (pipeline/build_stages.h). Every result
// is a record: a SnapshotFile container (a CRC-32 per section and over the whole file,
// store/snapshot_file.h) written atomically, so a process killed at any moment leaves a
// record either whole or absent, and a damaged one is refused when read.
//
//   DIR/manifest.cmaps            what the directory is a build of (inputs, options)
//   DIR/<stage>/<item>.cmaps      one record per unit of work of the stage
//   DIR/<stage>.done              the stage is complete: its records' names and sizes
#ifndef CMAPS_PIPELINE_INTERNAL_WORK_DIR_H_
#define CMAPS_PIPELINE_INTERNAL_WORK_DIR_H_

#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "cmaps/store/snapshot_file.h"

namespace cmaps::pipeline_internal {

class WorkDir {
 public:
  explicit WorkDir(std::filesystem::path root) : root_(std::move(root)) {}
  const std::filesystem::path& root() const { return root_; }

  // Creates the directory and writes the manifest, or checks that the manifest there
  // is `fingerprint` (FailedPrecondition naming the first differing line otherwise:
  // the directory holds another build).
  absl::Status Open(absl::string_view fingerprint) const;

  std::filesystem::path RecordPath(absl::string_view stage, absl::string_view item) const;
  absl::Status Write(absl::string_view stage, absl::string_view item,
                     const SnapshotFile& record) const;
  // NotFound when absent; DataLoss when damaged (checksum, truncation).
  absl::StatusOr<SnapshotFile> Read(absl::string_view stage,
                                    absl::string_view item) const;
  // True when the record is there and whole (read and checked).
  bool Has(absl::string_view stage, absl::string_view item) const;
  // True when the record file exists (not read).
  bool Exists(absl::string_view stage, absl::string_view item) const;

  // Writes DIR/<stage>.done when every item has a record; returns whether it did.
  absl::StatusOr<bool> MarkDoneIfComplete(absl::string_view stage,
                                          const std::vector<std::string>& items) const;
  // True when DIR/<stage>.done is whole and lists records that are all there with the
  // sizes it names.
  bool IsDone(absl::string_view stage) const;

 private:
  std::filesystem::path root_;
};

// A record's section, or an empty string when it has none; valid while `record` is.
const std::string& SectionOrEmpty(const SnapshotFile& record, absl::string_view tag);

}  // namespace cmaps::pipeline_internal

#endif  // CMAPS_PIPELINE_INTERNAL_WORK_DIR_H_
