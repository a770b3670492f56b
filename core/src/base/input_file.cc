#include "cmaps/base/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <ios>
#include <streambuf>
#include <utility>

#include "absl/strings/str_cat.h"
#include "cmaps/base/file_error.h"

namespace cmaps {
namespace {

absl::string_view TypeOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

// Reads `n` bytes at the descriptor's position; fewer only at the end of the file.
absl::StatusOr<size_t> ReadSome(int fd, char* out, size_t n, const std::string& name) {
  size_t done = 0;
  while (done < n) {
    const ssize_t got = ::read(fd, out + done, n - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return FileError("read", name, errno);
    if (got == 0) break;
    done += static_cast<size_t>(got);
  }
  return done;
}

// A read-only stream buffer over a descriptor it does not own.
class FdStreambuf : public std::streambuf {
 public:
  explicit FdStreambuf(int fd) : fd_(fd) {}

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    ssize_t got;
    do {
      got = ::read(fd_, buffer_.data(), buffer_.size());
    } while (got < 0 && errno == EINTR);
    // A read error must not look like the end of the file: istream's extractors
    // catch what underflow throws and set badbit, which the readers check.
    if (got < 0) throw std::ios_base::failure("read error");
    if (got == 0) return traits_type::eof();
    setg(buffer_.data(), buffer_.data(), buffer_.data() + got);
    return traits_type::to_int_type(*gptr());
  }

 private:
  int fd_;
  std::array<char, 1 << 16> buffer_;
};

class FdStream : public std::istream {
 public:
  explicit FdStream(int fd) : std::istream(nullptr), buffer_(fd) { rdbuf(&buffer_); }

 private:
  FdStreambuf buffer_;
};

}  // namespace

absl::StatusOr<InputFile> InputFile::Open(const std::filesystem::path& path,
                                          absl::string_view name) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return OpenError(path, name);
  InputFile file(fd, 0, std::string(name));
  struct stat info {};
  if (::fstat(fd, &info) != 0) return FileError("stat", name, errno);
  if (!S_ISREG(info.st_mode)) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": not a regular file (", TypeOf(info.st_mode), ")"));
  }
  // Regular files ignore O_NONBLOCK; cleared anyway so reads are plainly blocking.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  file.size_ = static_cast<uint64_t>(info.st_size);
  return file;
}

InputFile::InputFile(InputFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      size_(other.size_),
      name_(std::move(other.name_)) {}

InputFile& InputFile::operator=(InputFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    size_ = other.size_;
    name_ = std::move(other.name_);
  }
  return *this;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

absl::StatusOr<std::string> InputFile::ReadAll(uint64_t max_bytes) const {
  if (size_ > max_bytes) {
    return absl::ResourceExhaustedError(absl::StrCat(
        name_, ": ", size_, " bytes, over the limit of ", max_bytes, " bytes"));
  }
  std::string bytes(size_, '\0');
  absl::StatusOr<size_t> got = ReadSome(fd_, bytes.data(), bytes.size(), name_);
  if (!got.ok()) return got.status();
  bytes.resize(*got);  // the file shrank since it was opened: what is there
  return bytes;
}

std::unique_ptr<std::istream> InputFile::Stream() const {
  return std::make_unique<FdStream>(fd_);
}

absl::StatusOr<std::string> ReadInputFile(const std::filesystem::path& path,
                                          absl::string_view name, uint64_t max_bytes) {
  absl::StatusOr<InputFile> file = InputFile::Open(path, name);
  if (!file.ok()) return file.status();
  return file->ReadAll(max_bytes);
}

}  // namespace cmaps
