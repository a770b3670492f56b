// The attribute files of `cmaps transfer`: PLY colours (ascii and binary), OBJ UVs
// (seams refused), CSV values (kinds, errors), the CSV written back, the PNG encoding.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "transfer/attribute_colors.h"
#include "transfer/attribute_readers.h"
#include "transfer/attribute_writers.h"
#include "transfer/picture.h"
#include "transfer/png_writer.h"

namespace cmaps::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr char kPlyHeader[] =
    "ply\nformat %s 1.0\ncomment two vertices\nelement vertex 2\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    "property uchar alpha\nelement face 0\nproperty list uchar int vertex_indices\n"
    "end_header\n";

std::string Header(const char* format) {
  char text[512];
  std::snprintf(text, sizeof text, kPlyHeader, format);
  return text;
}

TEST(PlyColorsTest, ReadsAsciiAndBinaryColorsInZeroOne) {
  const std::string ascii = Header("ascii") + "0 0 0 255 0 51 255\n1 2 3 0 255 102 255\n";
  const absl::StatusOr<AttributeChannel> a = ReadPlyColors("a.ply", ascii);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->kind, AttributeKind::kColor);
  EXPECT_THAT(a->values, ElementsAre(1.0, 0.0, 0.2, 0.0, 1.0, 0.4));

  std::string binary = Header("binary_little_endian");
  for (const float xyz : {0.f, 0.f, 0.f})
    binary.append(reinterpret_cast<const char*>(&xyz), 4);
  binary.append("\xff\x00\x33\xff", 4);
  for (const float xyz : {1.f, 2.f, 3.f})
    binary.append(reinterpret_cast<const char*>(&xyz), 4);
  binary.append("\x00\xff\x66\xff", 4);
  const absl::StatusOr<AttributeChannel> b = ReadPlyColors("b.ply", binary);
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(b->values, a->values);
}

TEST(PlyColorsTest, RefusesFilesWithoutColorsOrTruncated) {
  const std::string no_colors =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n";
  EXPECT_THAT(ReadPlyColors("n.ply", no_colors).status().message(),
              HasSubstr("no red, green and blue"));
  // Refused from the header's count before reading (core's PLY parser checks it).
  EXPECT_THAT(
      ReadPlyColors("t.ply", Header("ascii") + "0 0 0 1 2\n").status().message(),
      HasSubstr("t.ply: header declares 2 vertices but the file can hold at most 0"));
  const std::string cut = Header("ascii") + "0 0 0 255 0 51 255\n1.000 2.000 3.000 0\n";
  EXPECT_THAT(ReadPlyColors("c.ply", cut).status().message(),
              HasSubstr("c.ply: truncated: the file ends in vertex 1 of 2"));
  const std::string two =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty uchar red\nproperty uchar r\n"
      "property uchar green\nproperty uchar blue\nend_header\n1 2 3 4\n";
  EXPECT_THAT(ReadPlyColors("two.ply", two).status().message(),
              HasSubstr("two properties of one colour (red and r)"));
}

TEST(PlyColorsTest, ScalesEachTypeToZeroOne) {
  const std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty ushort r\n"
      "property float diffuse_green\nproperty double b\nend_header\n";
  std::string body;
  const uint16_t reds[2] = {65535, 13107};
  const float greens[2] = {0.5f, -1.f};
  const double blues[2] = {2.0, std::nan("")};
  for (int v = 0; v < 2; ++v) {  // big endian by hand
    for (int k = 1; k >= 0; --k) body += static_cast<char>(reds[v] >> (8 * k));
    uint32_t g;
    std::memcpy(&g, &greens[v], 4);
    for (int k = 3; k >= 0; --k) body += static_cast<char>(g >> (8 * k));
    uint64_t b;
    std::memcpy(&b, &blues[v], 8);
    for (int k = 7; k >= 0; --k) body += static_cast<char>(b >> (8 * k));
  }
  const absl::StatusOr<AttributeChannel> colors = ReadPlyColors("s.ply", ply + body);
  ASSERT_TRUE(colors.ok()) << colors.status();
  EXPECT_THAT(colors->values, ElementsAre(1.0, 0.5, 1.0, 0.2, 0.0, 0.0));
}

constexpr char kObj[] =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
    "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
    "f 1/1 2/2 3/3\nf 2/2 4/4 3/3\n";

TEST(ObjUvsTest, TakesEachVertexsUvFromItsCorners) {
  const absl::StatusOr<AttributeChannel> uv = ReadObjUvs("q.obj", kObj);
  ASSERT_TRUE(uv.ok()) << uv.status();
  EXPECT_EQ(uv->kind, AttributeKind::kUv);
  EXPECT_THAT(uv->values, ElementsAre(0, 0, 1, 0, 0, 1, 1, 1));
}

TEST(ObjUvsTest, RefusesAVertexOnASeam) {
  const std::string seam = std::string(kObj) + "vt 0.5 0.5\nf 4/5 3/3 2/2\n";
  EXPECT_THAT(ReadObjUvs("s.obj", seam).status().message(),
              HasSubstr("vertex 3 has two different UVs"));
}

TEST(ValuesCsvTest, KindsFromTheHeaderOrTheFlag) {
  const absl::StatusOr<AttributeChannel> labels =
      ReadValuesCsv("l.csv", "vertex,label\n1,7\n0,-2\n", 2, std::nullopt);
  ASSERT_TRUE(labels.ok()) << labels.status();
  EXPECT_EQ(labels->kind, AttributeKind::kLabel);
  EXPECT_THAT(labels->labels, ElementsAre(-2, 7));
  const absl::StatusOr<AttributeChannel> scalar =
      ReadValuesCsv("s.csv", "0,0.5\n1,1.5\n", 2, std::nullopt);
  ASSERT_TRUE(scalar.ok());
  EXPECT_EQ(scalar->kind, AttributeKind::kScalar);
  const absl::StatusOr<AttributeChannel> uv =
      ReadValuesCsv("u.csv", "0,0.5,1\n1,1.5,2\n", 2, AttributeKind::kUv);
  ASSERT_TRUE(uv.ok());
  EXPECT_EQ(uv->kind, AttributeKind::kUv);
  EXPECT_EQ(ReadValuesCsv("v.csv", "0,1,2,3,4\n1,1,2,3,4\n", 2, std::nullopt)->kind,
            AttributeKind::kVector);
}

TEST(ValuesCsvTest, EveryVertexExactlyOnce) {
  EXPECT_THAT(ReadValuesCsv("m.csv", "0,1\n", 2, std::nullopt).status().message(),
              HasSubstr("values for 1 of the 2"));
  EXPECT_THAT(ReadValuesCsv("d.csv", "0,1\n0,2\n", 2, std::nullopt).status().message(),
              HasSubstr("listed twice"));
  EXPECT_THAT(ReadValuesCsv("r.csv", "0,1\n2,2\n", 2, std::nullopt).status().message(),
              HasSubstr("not a vertex"));
  EXPECT_THAT(ReadValuesCsv("c.csv", "0,1,2\n1,2,3\n", 2, AttributeKind::kColor)
                  .status()
                  .message(),
              HasSubstr("2 value columns"));
  EXPECT_THAT(ReadValuesCsv("f.csv", "0,x\n1,1\n", 2, std::nullopt).status().message(),
              HasSubstr("not a number"));
}

TEST(AttributeCsvTest, ReadsBackExactly) {
  AttributeChannel channel{"height", AttributeKind::kScalar, 1, {0.1, 1.0 / 3}, {}};
  const std::string csv = AttributeCsv(channel);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "vertex,height");
  const absl::StatusOr<AttributeChannel> back =
      ReadValuesCsv("h.csv", csv, 2, std::nullopt);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->name, "height");
  EXPECT_EQ(back->values, channel.values);
  AttributeChannel colors{"color", AttributeKind::kColor, 3, {0.5, 0.25, 1}, {}};
  EXPECT_EQ(ReadValuesCsv("c.csv", AttributeCsv(colors), 1, std::nullopt)->kind,
            AttributeKind::kColor);
}

TEST(PictureTest, SvgAndPngOfTwoTriangles) {
  TriangleMesh mesh;
  mesh.vertices.resize(3, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 2, 0.1;
  mesh.faces.resize(1, 3);
  mesh.faces << 0, 1, 2;
  const std::vector<Rgb> red(3, Rgb{1, 0, 0});
  const PicturePanel panels[2] = {{&mesh, red, "a <source>"}, {&mesh, red, "b"}};
  const std::string svg = SvgPicture(panels);
  EXPECT_THAT(svg, HasSubstr("a &lt;source&gt;"));
  EXPECT_THAT(svg, HasSubstr("fill=\"#"));
  int width = 0, height = 0;
  const std::vector<unsigned char> rgb = RasterPicture(panels, &width, &height);
  EXPECT_EQ(width, 2 * kPanelWidth);
  int reddish = 0;
  for (size_t p = 0; p < rgb.size(); p += 3) reddish += rgb[p] > 100 && rgb[p + 1] < 50;
  EXPECT_GT(reddish, 1000);  // the triangles are drawn
  const absl::StatusOr<std::string> png = EncodePng(rgb, width, height);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png->substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png->substr(png->size() - 8, 4), "IEND");
}

}  // namespace
}  // namespace cmaps::cli
