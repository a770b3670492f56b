#include "cmaps/pipeline/shape_files.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <system_error>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace cmaps {

bool IsMeshFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".off" || ext == ".obj" || ext == ".ply" || ext == ".stl";
}

absl::StatusOr<std::vector<std::filesystem::path>> ExpandShapePaths(
    std::span<const std::string> arguments) {
  std::vector<std::filesystem::path> files;
  for (const std::string& argument : arguments) {
    const std::filesystem::path path(argument);
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) {
      std::vector<std::filesystem::path> in_folder;
      // Every entry named like a mesh, whatever it is: the loader refuses what is not
      // a regular file (a folder, FIFO, device, dangling link) as it refuses such a
      // file given by name, so it fails the build or, with skip_invalid, is listed
      // as skipped with the reason. Nothing named *.off is left out silently.
      for (const auto& entry : std::filesystem::directory_iterator(path, error)) {
        if (IsMeshFile(entry.path())) in_folder.push_back(entry.path());
      }
      if (error) {
        return absl::UnavailableError(
            absl::StrCat("cannot list ", argument, ": ", error.message()));
      }
      if (in_folder.empty()) {
        return absl::InvalidArgumentError(
            absl::StrCat(argument, ": folder holds no .off/.obj/.ply/.stl file"));
      }
      std::sort(in_folder.begin(), in_folder.end());
      files.insert(files.end(), in_folder.begin(), in_folder.end());
    } else if (std::filesystem::exists(path, error)) {
      files.push_back(path);
    } else {
      return absl::NotFoundError(absl::StrCat(argument, ": no such file or folder"));
    }
  }
  std::set<std::string> stems;
  for (const std::filesystem::path& file : files) {
    if (!stems.insert(file.stem().string()).second) {
      return absl::InvalidArgumentError(absl::StrCat(
          file.string(), ": another input has the same name '", file.stem().string(),
          "' (shape names are file stems and must be unique)"));
    }
  }
  return files;
}

}  // namespace cmaps
