#include "cmaps/mesh/off_writer.h"

#include <cstdio>
#include <system_error>

#include "absl/strings/str_cat.h"

namespace cmaps {

absl::Status WriteOff(const TriangleMesh& mesh, const std::filesystem::path& path) {
  const std::filesystem::path temp = path.string() + ".tmp";
  std::FILE* file = std::fopen(temp.c_str(), "w");
  if (file == nullptr) {
    return absl::UnavailableError(absl::StrCat("cannot write ", path.string()));
  }
  std::fprintf(file, "OFF\n%d %d 0\n", mesh.num_vertices(), mesh.num_faces());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    std::fprintf(file, "%.17g %.17g %.17g\n", mesh.vertices(v, 0), mesh.vertices(v, 1),
                 mesh.vertices(v, 2));
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    std::fprintf(file, "3 %d %d %d\n", mesh.faces(f, 0), mesh.faces(f, 1),
                 mesh.faces(f, 2));
  }
  const bool ok = std::ferror(file) == 0;
  if (std::fclose(file) != 0 || !ok) {
    std::filesystem::remove(temp);
    return absl::DataLossError(absl::StrCat("failed writing ", path.string()));
  }
  std::error_code error;
  std::filesystem::rename(temp, path, error);
  if (error) {
    return absl::UnavailableError(
        absl::StrCat("cannot rename into ", path.string(), ": ", error.message()));
  }
  return absl::OkStatus();
}

}  // namespace cmaps
