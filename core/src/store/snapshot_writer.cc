#include "cmaps/store/snapshot_writer.h"

#include <unistd.h>

#include <cerrno>
#include <utility>

#include "absl/strings/str_cat.h"
#include "cmaps/base/atomic_file.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/store/snapshot_file.h"
#include "store/internal/snapshot_header.h"

namespace cmaps {
namespace {

// Appends up to this many bytes in memory before writing them; larger appends go to the
// file directly.
constexpr size_t kBufferSize = size_t{1} << 20;
constexpr size_t kTrailerSize = 4;

}  // namespace

struct SnapshotWriter::State {
  std::filesystem::path path;
  std::filesystem::path temporary;
  int fd = -1;
  std::vector<Section> sections;
  std::vector<uint64_t> sizes;
  std::vector<uint32_t> crcs;
  // The section being written: sections[current], or none before the first BeginSection.
  int current = -1;
  // CRC-32 and size of every payload byte so far, in file order.
  uint32_t payload_crc = 0;
  uint64_t payload_size = 0;
  std::string buffer;
  // The first error; once set, the temporary file is gone.
  absl::Status failure;

  ~State() { Discard(); }

  // Removes the temporary file (once).
  void Discard() {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (!temporary.empty()) DiscardTemporaryFile(temporary);
    temporary.clear();
  }

  absl::Status Fail(absl::Status status) {
    if (failure.ok()) failure = std::move(status);
    Discard();
    return failure;
  }

  absl::Status FailFromErrno(const char* what) {
    const int error = errno;
    return Fail(FileError(what, temporary.string(), error));
  }

  // Writes all of `bytes` at `offset`, or at the end of what was written when offset < 0.
  absl::Status WriteAll(std::string_view bytes, int64_t offset = -1) {
    const absl::Status status = WriteFully(fd, bytes, temporary, offset);
    return status.ok() ? status : Fail(status);
  }

  absl::Status Flush() {
    const absl::Status status = WriteAll(buffer);
    buffer.clear();
    return status;
  }

  // Folds the current section's CRC into the running CRC of the payloads.
  void EndSection() {
    if (current < 0) return;
    payload_crc = Crc32Combine(payload_crc, crcs[current], sizes[current]);
    payload_size += sizes[current];
  }
};

SnapshotWriter::SnapshotWriter(std::unique_ptr<State> state) : state_(std::move(state)) {}
SnapshotWriter::SnapshotWriter(SnapshotWriter&& other) noexcept = default;
SnapshotWriter& SnapshotWriter::operator=(SnapshotWriter&& other) noexcept = default;
SnapshotWriter::~SnapshotWriter() = default;

absl::StatusOr<SnapshotWriter> SnapshotWriter::Create(const std::filesystem::path& path,
                                                      std::vector<Section> sections) {
  for (size_t i = 0; i < sections.size(); ++i) {
    if (sections[i].tag.size() != 4) {
      return absl::InvalidArgumentError(absl::StrCat(
          "snapshot section tag '", sections[i].tag, "' is not 4 characters"));
    }
    if (i > 0 && !(sections[i - 1].tag < sections[i].tag)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "snapshot sections must be in increasing order of tag: ", sections[i - 1].tag,
          " before ", sections[i].tag));
    }
  }
  auto state = std::make_unique<State>();
  state->path = path;
  state->sizes.assign(sections.size(), 0);
  state->crcs.assign(sections.size(), 0);
  state->sections = std::move(sections);
  state->temporary = TemporaryPathFor(path);
  absl::StatusOr<int> fd = OpenTemporaryFile(state->temporary);
  if (!fd.ok()) return state->Fail(fd.status());
  state->fd = *fd;
  // Room for the header and the table, filled in by Commit.
  CMAPS_RETURN_IF_ERROR(state->WriteAll(
      std::string(store_internal::SnapshotHeaderSize(state->sections.size()), '\0')));
  return SnapshotWriter(std::move(state));
}

absl::Status SnapshotWriter::BeginSection(std::string_view tag) {
  State& s = *state_;
  if (!s.failure.ok()) return s.failure;
  const size_t next = static_cast<size_t>(s.current + 1);
  if (next >= s.sections.size() || s.sections[next].tag != tag) {
    return s.Fail(absl::FailedPreconditionError(absl::StrCat(
        "snapshot section ", absl::string_view(tag.data(), tag.size()),
        " begun out of order; the next one is ",
        next < s.sections.size() ? s.sections[next].tag : "none (all were written)")));
  }
  s.EndSection();
  s.current = static_cast<int>(next);
  return absl::OkStatus();
}

absl::Status SnapshotWriter::Append(std::string_view bytes) {
  State& s = *state_;
  if (!s.failure.ok()) return s.failure;
  if (s.current < 0) {
    return s.Fail(absl::FailedPreconditionError(
        "snapshot bytes appended before any section was begun"));
  }
  s.crcs[s.current] = Crc32(bytes, s.crcs[s.current]);
  s.sizes[s.current] += bytes.size();
  if (s.buffer.size() + bytes.size() > kBufferSize) CMAPS_RETURN_IF_ERROR(s.Flush());
  if (bytes.size() >= kBufferSize) return s.WriteAll(bytes);
  s.buffer.append(bytes);
  return absl::OkStatus();
}

absl::Status SnapshotWriter::Commit() {
  State& s = *state_;
  if (!s.failure.ok()) return s.failure;
  if (static_cast<size_t>(s.current + 1) != s.sections.size()) {
    return s.Fail(absl::FailedPreconditionError(
        absl::StrCat("snapshot section ", s.sections[s.current + 1].tag,
                     " was not written before the commit")));
  }
  s.EndSection();
  CMAPS_RETURN_IF_ERROR(s.Flush());
  std::vector<store_internal::SectionHeader> headers;
  for (size_t i = 0; i < s.sections.size(); ++i) {
    headers.push_back({s.sections[i].tag, s.sections[i].version, s.sizes[i], s.crcs[i]});
  }
  const std::string header = store_internal::EncodeSnapshotHeader(headers);
  CMAPS_RETURN_IF_ERROR(s.WriteAll(header, 0));
  const uint32_t trailer = Crc32Combine(Crc32(header), s.payload_crc, s.payload_size);
  CMAPS_RETURN_IF_ERROR(s.WriteAll(
      std::string_view(reinterpret_cast<const char*>(&trailer), kTrailerSize)));
  const int fd = std::exchange(s.fd, -1);
  if (::close(fd) != 0) return s.FailFromErrno("close");
  // CommitTemporaryFile removes the temporary itself when it fails.
  const absl::Status committed = CommitTemporaryFile(s.temporary, s.path);
  s.temporary.clear();
  if (!committed.ok()) return s.Fail(committed);
  s.failure = absl::FailedPreconditionError("snapshot already committed");
  return absl::OkStatus();
}

}  // namespace cmaps
