// Checks that a reader refuses a FIFO given as its input at once, without a test that
// can hang: the reader runs in a thread, and when it has not returned in time the FIFO
// is opened for writing and closed, which lets an open() blocked on it return (and a
// read see the end), so that the regression fails fast instead of timing out.
#ifndef CMAPS_TESTS_TESTING_FIFO_H_
#define CMAPS_TESTS_TESTING_FIFO_H_

#include <chrono>
#include <filesystem>
#include <functional>

#include "absl/status/status.h"

namespace cmaps::test {

// Makes a FIFO at `path` (mkfifo) and returns `read(path)`'s status, or
// DeadlineExceeded("blocked on the FIFO ...") when the read was still running after
// `limit` (its own status is then dropped).
absl::Status ReadFromFifo(
    const std::filesystem::path& path,
    const std::function<absl::Status(const std::filesystem::path&)>& read,
    std::chrono::milliseconds limit = std::chrono::seconds(5));

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_FIFO_H_
