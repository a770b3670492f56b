// PLY meshes: x/y/z of "vertex" and the index list of "face" (ply_header.h and
// ply_body.h parse the rest, shared with the vertex property reader); every other
// element and property is skipped.
#include "mesh/internal/ply_reader.h"

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "mesh/internal/ply_body.h"
#include "mesh/internal/ply_header.h"

namespace cmaps::mesh_internal {
namespace {

// Which properties of the vertex and face elements cmaps reads.
struct Layout {
  int vertex_element = -1;
  int face_element = -1;
  int xyz[3] = {-1, -1, -1};  // property indices in the vertex element
  int face_indices = -1;      // property index in the face element
};

absl::Status FindXyz(const PlyElement& vertex, Layout* layout) {
  for (int p = 0; p < static_cast<int>(vertex.properties.size()); ++p) {
    const PlyHeaderProperty& property = vertex.properties[p];
    const int axis = property.name == "x"   ? 0
                     : property.name == "y" ? 1
                     : property.name == "z" ? 2
                                            : -1;
    if (axis < 0) continue;
    if (property.is_list) {
      return absl::InvalidArgumentError(
          absl::StrCat("vertex property ", property.name, " is a list"));
    }
    layout->xyz[axis] = p;
  }
  if (layout->xyz[0] < 0 || layout->xyz[1] < 0 || layout->xyz[2] < 0) {
    return absl::InvalidArgumentError("the vertex element lacks property x, y or z");
  }
  return absl::OkStatus();
}

absl::Status FindFaceIndices(const PlyElement& face, Layout* layout) {
  for (int p = 0; p < static_cast<int>(face.properties.size()); ++p) {
    const PlyHeaderProperty& property = face.properties[p];
    if (property.name == "vertex_indices" || property.name == "vertex_index") {
      if (!property.is_list || !IsInteger(property.type)) {
        return absl::InvalidArgumentError(
            absl::StrCat("face property ", property.name, " is not a list of integers"));
      }
      layout->face_indices = p;
    }
  }
  if (layout->face_indices < 0) {
    return absl::InvalidArgumentError("the face element lacks a vertex_indices list");
  }
  return absl::OkStatus();
}

absl::Status FindLayout(const PlyHeader& header, Layout* layout) {
  CMAPS_RETURN_IF_ERROR(FindPlyElement(header, "vertex", &layout->vertex_element));
  CMAPS_RETURN_IF_ERROR(FindPlyElement(header, "face", &layout->face_element));
  if (layout->vertex_element < 0) return absl::InvalidArgumentError("no vertex element");
  if (layout->face_element < 0) {
    return absl::InvalidArgumentError("no face element (a point cloud, not a mesh)");
  }
  CMAPS_RETURN_IF_ERROR(FindXyz(header.elements[layout->vertex_element], layout));
  return FindFaceIndices(header.elements[layout->face_element], layout);
}

// Vertices and faces into the builder, as the body is read.
class MeshSink : public PlyRecordSink {
 public:
  MeshSink(const Layout& layout, MeshBuilder* builder)
      : layout_(layout), builder_(builder) {}

  PlyUse Use(int element, int property) const override {
    if (element == layout_.vertex_element) {
      const bool axis = property == layout_.xyz[0] || property == layout_.xyz[1] ||
                        property == layout_.xyz[2];
      return axis ? PlyUse::kScalar : PlyUse::kSkip;
    }
    if (element == layout_.face_element && property == layout_.face_indices) {
      return PlyUse::kList;
    }
    return PlyUse::kSkip;
  }
  absl::Status Take(int element, int64_t, const PlyRecord& record) override {
    if (element == layout_.vertex_element) {
      return builder_->AddVertex(record.scalars[layout_.xyz[0]],
                                 record.scalars[layout_.xyz[1]],
                                 record.scalars[layout_.xyz[2]]);
    }
    if (element == layout_.face_element) return builder_->AddFace(record.list);
    return absl::OkStatus();
  }

 private:
  const Layout& layout_;
  MeshBuilder* builder_;
};

}  // namespace

absl::Status ReadPly(absl::string_view data, MeshBuilder* builder) {
  PlyHeader header;
  CMAPS_RETURN_IF_ERROR(ParsePlyHeader(data, &header));
  builder->set_format(PlyFormatName(header.encoding));
  Layout layout;
  CMAPS_RETURN_IF_ERROR(FindLayout(header, &layout));
  CMAPS_RETURN_IF_ERROR(CheckPlyBody(header, data));
  const int64_t num_vertices = header.elements[layout.vertex_element].count;
  const int64_t num_faces = header.elements[layout.face_element].count;
  CMAPS_RETURN_IF_ERROR(builder->CheckLimits(num_vertices, num_faces));
  builder->Reserve(num_vertices, num_faces);
  MeshSink sink(layout, builder);
  CMAPS_RETURN_IF_ERROR(ReadPlyBody(header, data, &sink));
  return builder->Finish();
}

}  // namespace cmaps::mesh_internal
