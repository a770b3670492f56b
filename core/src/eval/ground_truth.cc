// Reading and writing the template ground truth of the benchmark folders.
#include "cmaps/eval/ground_truth.h"

#include <numeric>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "eval/internal/text_file.h"

namespace cmaps {

absl::StatusOr<std::vector<int>> ReadVts(const std::filesystem::path& path,
                                         int num_vertices) {
  absl::StatusOr<std::vector<long long>> values =
      eval_internal::ReadIntegerFile(path, num_vertices);
  if (!values.ok()) return values.status();
  if (values->empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path.string(), ": no entries"));
  }
  std::vector<int> ids(values->size());
  for (size_t k = 0; k < values->size(); ++k) {
    const long long id = (*values)[k];
    // Entries are one per line with no gaps, so entry k is on line k + 1.
    if (id < 1 || id > num_vertices) {
      return absl::InvalidArgumentError(
          absl::StrCat(path.string(), ":", k + 1, ": vertex id ", id, " outside [1, ",
                       num_vertices, "] (.vts ids are 1-based)"));
    }
    ids[k] = static_cast<int>(id - 1);
  }
  return ids;
}

absl::Status WriteVts(std::span<const int> vertex_ids,
                      const std::filesystem::path& path) {
  std::string contents;
  contents.reserve(vertex_ids.size() * 6);
  for (size_t k = 0; k < vertex_ids.size(); ++k) {
    if (vertex_ids[k] < 0) {
      return absl::InvalidArgumentError(absl::StrCat("writing ", path.string(),
                                                     ": negative vertex id ",
                                                     vertex_ids[k], " at entry ", k));
    }
    absl::StrAppend(&contents, static_cast<long long>(vertex_ids[k]) + 1, "\n");
  }
  return eval_internal::WriteTextFileAtomically(path, contents);
}

absl::StatusOr<ShapeGroundTruth> ReadTemplateGroundTruth(
    const std::filesystem::path& collection_dir, const std::string& shape_name,
    int num_vertices) {
  const std::filesystem::path corres = collection_dir / "corres";
  ShapeGroundTruth truth;
  absl::StatusOr<std::vector<int>> direct =
      ReadVts(corres / (shape_name + ".vts"), num_vertices);
  if (!direct.ok()) return direct.status();
  truth.template_to_vertex = *std::move(direct);

  const std::filesystem::path sym_path = corres / (shape_name + ".sym.vts");
  std::error_code error;
  if (std::filesystem::exists(sym_path, error)) {
    absl::StatusOr<std::vector<int>> mirrored = ReadVts(sym_path, num_vertices);
    if (!mirrored.ok()) return mirrored.status();
    if (mirrored->size() != truth.template_to_vertex.size()) {
      return absl::InvalidArgumentError(absl::StrCat(
          sym_path.string(), " lists ", mirrored->size(), " template points but ",
          shape_name, ".vts lists ", truth.template_to_vertex.size()));
    }
    truth.template_to_vertex_mirrored = *std::move(mirrored);
  }
  return truth;
}

ShapeGroundTruth IdentityGroundTruth(int num_vertices) {
  ShapeGroundTruth truth;
  truth.template_to_vertex.resize(std::max(num_vertices, 0));
  std::iota(truth.template_to_vertex.begin(), truth.template_to_vertex.end(), 0);
  return truth;
}

}  // namespace cmaps
