// The picture of `cmaps transfer --picture`: source and target side by side, each
// coloured by its attribute (attribute_colors.h) and seen as mesh_view.h describes,
// as an SVG (one polygon per triangle, titles as text) or a PNG (rasterised, 2x
// supersampled), chosen by the file's extension.
#ifndef CMAPS_CLIENT_TRANSFER_PICTURE_H_
#define CMAPS_CLIENT_TRANSFER_PICTURE_H_

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "cmaps/mesh/triangle_mesh.h"
#include "transfer/attribute_colors.h"

namespace cmaps::cli {

struct PicturePanel {
  const TriangleMesh* mesh = nullptr;
  std::vector<Rgb> colors;  // per vertex
  std::string title;
};

// Pixels of one panel.
inline constexpr int kPanelWidth = 420;
inline constexpr int kPanelHeight = 560;

std::string SvgPicture(std::span<const PicturePanel> panels);
// RGB rows, top first, 3 bytes per pixel.
std::vector<unsigned char> RasterPicture(std::span<const PicturePanel> panels, int* width,
                                         int* height);

// .svg or .png by extension (else InvalidArgument), written atomically.
absl::Status WritePicture(const std::filesystem::path& path,
                          std::span<const PicturePanel> panels);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_TRANSFER_PICTURE_H_
