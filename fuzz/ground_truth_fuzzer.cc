// Fuzz target of the benchmark ground-truth readers (eval/ground_truth.h ReadVts,
// eval/side_labels.h ReadSideLabels): they read files, so the bytes go to a file of this
// process first. Shapes of kVertices vertices, so that ids and label counts can be
// right or wrong.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "cmaps/eval/ground_truth.h"
#include "cmaps/eval/side_labels.h"

namespace {

constexpr int kVertices = 8;

// The file of this process, removed at exit (libFuzzer and the replay both end through
// exit(), which runs static destructors).
struct InputFile {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("cmaps_ground_truth_fuzz_" + std::to_string(::getpid()) + ".txt");
  ~InputFile() {
    std::error_code error;
    std::filesystem::remove(path, error);
  }
};

const std::filesystem::path& InputPath() {
  static const InputFile file;
  return file.path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(InputPath(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) return 0;
  }
  (void)cmaps::ReadVts(InputPath(), kVertices);
  (void)cmaps::ReadSideLabels(InputPath(), kVertices);
  return 0;
}
