// Turns the user's --shapes arguments (folders and files) into the list of mesh files
// of a collection.
#ifndef CMAPS_PIPELINE_SHAPE_FILES_H_
#define CMAPS_PIPELINE_SHAPE_FILES_H_

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace cmaps {

// True for the extensions cmaps reads: .off .obj .ply .stl (any case).
bool IsMeshFile(const std::filesystem::path& path);

// A folder contributes its mesh files (not recursively) sorted by name; a file is taken
// as given. Fails on a path that does not exist, a folder without meshes, and two files
// with the same stem (shape names must be unique).
absl::StatusOr<std::vector<std::filesystem::path>> ExpandShapePaths(
    std::span<const std::string> arguments);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_SHAPE_FILES_H_
