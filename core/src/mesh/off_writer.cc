#include "cmaps/mesh/off_writer.h"

#include <string>

#include "absl/strings/str_format.h"
#include "cmaps/base/atomic_file.h"

namespace cmaps {

absl::Status WriteOff(const TriangleMesh& mesh, const std::filesystem::path& path) {
  std::string text =
      absl::StrFormat("OFF\n%d %d 0\n", mesh.num_vertices(), mesh.num_faces());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    absl::StrAppendFormat(&text, "%.17g %.17g %.17g\n", mesh.vertices(v, 0),
                          mesh.vertices(v, 1), mesh.vertices(v, 2));
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    absl::StrAppendFormat(&text, "3 %d %d %d\n", mesh.faces(f, 0), mesh.faces(f, 1),
                          mesh.faces(f, 2));
  }
  return WriteFileAtomically(path, text);
}

}  // namespace cmaps
