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

// A folder contributes its entries named like mesh files (not recursively) sorted by
// name, including those that are no regular file (a folder "d.off", a FIFO, a link to a
// device, a dangling link): loading refuses them as it refuses them given by name, so
// none is left out silently. A file is taken as given. Fails on a path that does not
// exist, a folder without meshes, and two files with the same stem (shape names must be
// unique).
absl::StatusOr<std::vector<std::filesystem::path>> ExpandShapePaths(
    std::span<const std::string> arguments);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_SHAPE_FILES_H_
