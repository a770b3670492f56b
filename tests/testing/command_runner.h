// Running the project's binaries from tests: a shell command line with its exit status
// and its output, and reading back the files it wrote.
#ifndef CMAPS_TESTS_TESTING_COMMAND_RUNNER_H_
#define CMAPS_TESTS_TESTING_COMMAND_RUNNER_H_

#include <filesystem>
#include <string>

namespace cmaps::test {

struct CommandResult {
  int exit_status;     // -1 when the command did not exit normally
  std::string output;  // stdout and stderr together
};

// Runs `command_line` with sh, bounded by coreutils' timeout (exit status 124 when it
// ran out). For environment variables: "env NAME=value binary args".
CommandResult RunCommand(const std::string& command_line, int timeout_seconds = 300);

// The whole file, byte for byte ("" when it cannot be read).
std::string ReadFileBytes(const std::filesystem::path& path);

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_COMMAND_RUNNER_H_
