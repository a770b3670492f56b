// Writes a snapshot file (store/snapshot_file.h, docs/SNAPSHOT.md) section by section,
// straight into the temporary file of an atomic write (base/atomic_file.h), so that a
// snapshot larger than memory can be written: the writer holds only a buffer of at most
// 1 MiB, whatever the caller appends. The file's bytes are those of
// SnapshotFile::Serialize for the same sections, versions and payloads.
//
// The section table, before the payloads, holds every payload's size and CRC-32: the
// writer leaves room for it, computes both while the payloads go by, and writes the
// table into that room at the end. The trailer's CRC-32 (over the table and the
// payloads) is combined from the CRCs of those two parts (Crc32Combine), so nothing is
// read back.
//
//   CMAPS_ASSIGN_OR_RETURN(SnapshotWriter out,
//                          SnapshotWriter::Create(path, {{"INIT"}, {"NETW"}}));
//   CMAPS_RETURN_IF_ERROR(out.BeginSection("INIT"));
//   CMAPS_RETURN_IF_ERROR(out.Append(bytes));  // as many times as needed
//   CMAPS_RETURN_IF_ERROR(out.BeginSection("NETW"));
//   ...
//   CMAPS_RETURN_IF_ERROR(out.Commit());
//
// Nothing appears at `path` unless Commit succeeds: the first error (of the file system
// or of the caller's order) removes the temporary file, and every later call returns
// that error; a writer destroyed before Commit removes it too.
#ifndef CMAPS_STORE_SNAPSHOT_WRITER_H_
#define CMAPS_STORE_SNAPSHOT_WRITER_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace cmaps {

class SnapshotWriter {
 public:
  struct Section {
    std::string tag;  // exactly 4 characters
    uint32_t version = 1;
  };

  // Starts the write of `path`: creates its temporary file, with room for the header
  // and the table of `sections`. InvalidArgument, before any file is made, unless the
  // tags are 4 characters each and in strictly increasing order (SnapshotFile's order,
  // by tag, so that the bytes are Serialize's); a file-system error otherwise.
  static absl::StatusOr<SnapshotWriter> Create(const std::filesystem::path& path,
                                               std::vector<Section> sections);

  SnapshotWriter(SnapshotWriter&& other) noexcept;
  SnapshotWriter& operator=(SnapshotWriter&& other) noexcept;
  ~SnapshotWriter();

  // Ends the current section and starts `tag`, which must be the next of Create's list
  // (FailedPrecondition otherwise). A section begun and given no bytes is empty.
  absl::Status BeginSection(std::string_view tag);
  // Adds `bytes` to the current section (FailedPrecondition before the first
  // BeginSection).
  absl::Status Append(std::string_view bytes);
  // Ends the last section, writes the table and the trailer, then commits the file
  // (fsync, rename onto `path`, fsync of the folder). FailedPrecondition when a section
  // of Create's list was not begun.
  absl::Status Commit();

 private:
  struct State;
  explicit SnapshotWriter(std::unique_ptr<State> state);

  std::unique_ptr<State> state_;
};

}  // namespace cmaps

#endif  // CMAPS_STORE_SNAPSHOT_WRITER_H_
