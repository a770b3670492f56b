// Private helpers for the small line-oriented text formats of the benchmarks (.vts
// vertex lists, .labels side labels): bounded whole-file reads, line splitting and
// atomic writes.
#ifndef CMAPS_EVAL_INTERNAL_TEXT_FILE_H_
#define CMAPS_EVAL_INTERNAL_TEXT_FILE_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace cmaps::eval_internal {

// Refuse text files larger than this (64 MiB; a 5000-line .vts is 25 KB), which also
// bounds the parsed values to 256 MB.
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{64} << 20;

// The whole file; NotFound when missing, ResourceExhausted when over the limit.
absl::StatusOr<std::string> ReadTextFile(const std::filesystem::path& path);

// One integer per line, blanks around it allowed. Returns the values; trailing blank
// lines are dropped, a blank line before the last value is an error. Errors are
// InvalidArgument "<path>:<line>: <what>".
absl::StatusOr<std::vector<long long>> ParseIntegerLines(
    absl::string_view text, const std::filesystem::path& path);

// ReadTextFile then ParseIntegerLines, for a file that describes the vertices of a
// shape of `num_vertices` vertices (InvalidArgument when num_vertices < 1).
absl::StatusOr<std::vector<long long>> ReadIntegerFile(const std::filesystem::path& path,
                                                       int num_vertices);

// Writes `contents` to `path` atomically (base/atomic_file.h: a unique temporary file,
// then a rename).
absl::Status WriteTextFileAtomically(const std::filesystem::path& path,
                                     absl::string_view contents);

}  // namespace cmaps::eval_internal

#endif  // CMAPS_EVAL_INTERNAL_TEXT_FILE_H_
