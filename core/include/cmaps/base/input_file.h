// Opening a file a user names as input (a mesh, a CSV, a snapshot, a pairs or token
// file) so that a FIFO, a device or a folder given by mistake is refused at once with
// "<name>: not a regular file (<what it is>)" (InvalidArgument), instead of blocking in
// open() until some writer appears (a FIFO) or being read forever (/dev/zero).
//
// The open uses O_NONBLOCK, so that opening a FIFO returns at once, and the type is
// taken from the open descriptor (fstat), so that a path swapped between a check and
// the open cannot slip through. Failures of the open itself are FileError's codes.
#ifndef CMAPS_BASE_INPUT_FILE_H_
#define CMAPS_BASE_INPUT_FILE_H_

#include <cstdint>
#include <filesystem>
#include <istream>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace cmaps {

// An open regular file, closed with this object.
class InputFile {
 public:
  // `name` is how the file is named to the user in errors.
  static absl::StatusOr<InputFile> Open(const std::filesystem::path& path,
                                        absl::string_view name);
  static absl::StatusOr<InputFile> Open(const std::filesystem::path& path) {
    return Open(path, path.string());
  }

  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&& other) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile();

  int fd() const { return fd_; }
  // The size when it was opened.
  uint64_t size() const { return size_; }
  const std::string& name() const { return name_; }

  // The whole file; ResourceExhausted when it is over `max_bytes` (checked before
  // anything is read).
  absl::StatusOr<std::string> ReadAll(uint64_t max_bytes) const;

  // A stream over the file from its current position, for line-by-line readers; a read
  // error sets its badbit. This object must outlive the stream.
  std::unique_ptr<std::istream> Stream() const;

 private:
  InputFile(int fd, uint64_t size, std::string name)
      : fd_(fd), size_(size), name_(std::move(name)) {}
  int fd_ = -1;
  uint64_t size_ = 0;
  std::string name_;
};

// InputFile::Open(path, name), then ReadAll(max_bytes).
absl::StatusOr<std::string> ReadInputFile(const std::filesystem::path& path,
                                          absl::string_view name, uint64_t max_bytes);

}  // namespace cmaps

#endif  // CMAPS_BASE_INPUT_FILE_H_
