// Tests of initial maps made from a benchmark folder (meshes + corres/*.vts), on small
// folders written by the test itself.
#include "cmaps/maps/synthetic_initial_maps.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "cmaps/eval/ground_truth.h"
#include "cmaps/mesh/off_writer.h"

namespace cmaps {
namespace {

using ::testing::HasSubstr;

// A w x h grid, two triangles per cell, vertex ids shifted by `rotate` (mod #V) so
// that different shapes have different vertex numberings.
TriangleMesh Grid(int w, int h, int rotate) {
  const int n = w * h;
  auto id = [&](int x, int y) { return (y * w + x + rotate) % n; };
  TriangleMesh mesh;
  mesh.vertices.resize(n, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) mesh.vertices.row(id(x, y)) << x, y, 0.1 * x * y;
  }
  mesh.faces.resize(2 * (w - 1) * (h - 1), 3);
  int f = 0;
  for (int y = 0; y + 1 < h; ++y) {
    for (int x = 0; x + 1 < w; ++x) {
      mesh.faces.row(f++) << id(x, y), id(x + 1, y), id(x, y + 1);
      mesh.faces.row(f++) << id(x + 1, y), id(x + 1, y + 1), id(x, y + 1);
    }
  }
  return mesh;
}

class SyntheticInitialMapsTest : public ::testing::Test {
 protected:
  static constexpr int kW = 5, kH = 4;
  void SetUp() override {
    // One folder per test: ctest runs the tests of this fixture in parallel processes.
    dir_ = std::filesystem::path(::testing::TempDir()) / "synthetic_initial_maps_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "corres");
    for (int i = 0; i < 3; ++i) {
      const std::string name = "shape" + std::to_string(i);
      ASSERT_TRUE(WriteOff(Grid(kW, kH, 3 * i), dir_ / (name + ".off")).ok());
      // Template point k = grid position k; its vertex in shape i is shifted by 3 i.
      std::vector<int> vts, sym;
      for (int k = 0; k < kW * kH; ++k) {
        const int x = k % kW, y = k / kW;
        vts.push_back((k + 3 * i) % (kW * kH));
        sym.push_back((y * kW + (kW - 1 - x) + 3 * i) % (kW * kH));
      }
      truth_.push_back(vts);
      mirror_.push_back(sym);
      ASSERT_TRUE(WriteVts(vts, dir_ / "corres" / (name + ".vts")).ok());
      ASSERT_TRUE(WriteVts(sym, dir_ / "corres" / (name + ".sym.vts")).ok());
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;
  std::vector<std::vector<int>> truth_, mirror_;
};

TEST_F(SyntheticInitialMapsTest, TemplateGroundTruthForAllPairs) {
  SyntheticMapsOptions options;
  const absl::StatusOr<SyntheticMaps> maps = MakeSyntheticInitialMaps(dir_, options);
  ASSERT_TRUE(maps.ok()) << maps.status();
  EXPECT_EQ(maps->shape_names, (std::vector<std::string>{"shape0", "shape1", "shape2"}));
  ASSERT_EQ(maps->maps.size(), 6u);
  for (const VertexMap& map : maps->maps) {
    EXPECT_EQ(map.source_vertices, truth_[map.source]);
    EXPECT_EQ(map.target_vertices, truth_[map.target]);
  }
  options.corruption.flip_fraction = 1.0;
  options.shapes = {"shape2", "shape0"};
  const absl::StatusOr<SyntheticMaps> flipped = MakeSyntheticInitialMaps(dir_, options);
  ASSERT_TRUE(flipped.ok()) << flipped.status();
  EXPECT_EQ(flipped->shape_names, (std::vector<std::string>{"shape2", "shape0"}));
  ASSERT_EQ(flipped->maps.size(), 2u);
  // Shape index 0 is shape2 here.
  EXPECT_EQ(flipped->maps[0].source_vertices, truth_[2]);
  EXPECT_EQ(flipped->maps[0].target_vertices, mirror_[0]);
  EXPECT_EQ(flipped->summary.flipped_maps, 2);
}

TEST_F(SyntheticInitialMapsTest, IdentityGroundTruthWithoutCorres) {
  std::filesystem::remove_all(dir_ / "corres");
  SyntheticMapsOptions options;
  options.pairs.degree = 1;
  const absl::StatusOr<SyntheticMaps> maps = MakeSyntheticInitialMaps(dir_, options);
  ASSERT_TRUE(maps.ok()) << maps.status();
  for (const VertexMap& map : maps->maps) {
    ASSERT_EQ(map.source_vertices.size(), static_cast<size_t>(kW * kH));
    for (int k = 0; k < kW * kH; ++k) {
      EXPECT_EQ(map.source_vertices[k], k);
      EXPECT_EQ(map.target_vertices[k], k);
    }
  }
  options.corruption.flip_fraction = 0.5;  // identity has no mirror
  EXPECT_THAT(MakeSyntheticInitialMaps(dir_, options).status().message(),
              HasSubstr("no mirrored ground truth"));
}

TEST_F(SyntheticInitialMapsTest, Errors) {
  SyntheticMapsOptions options;
  EXPECT_EQ(MakeSyntheticInitialMaps(dir_ / "missing", options).status().code(),
            absl::StatusCode::kNotFound);
  options.shapes = {"shape0", "nope"};
  EXPECT_EQ(MakeSyntheticInitialMaps(dir_, options).status().code(),
            absl::StatusCode::kNotFound);
  options.shapes = {"shape0", "shape0"};
  EXPECT_THAT(MakeSyntheticInitialMaps(dir_, options).status().message(),
              HasSubstr("twice"));
  options.shapes = {"shape1"};
  EXPECT_THAT(MakeSyntheticInitialMaps(dir_, options).status().message(),
              HasSubstr("at least 2"));
  options.shapes.clear();
  options.corruption.wrong_fraction = 2.0;
  EXPECT_FALSE(MakeSyntheticInitialMaps(dir_, options).ok());
  options.corruption.wrong_fraction = 0.0;
  std::filesystem::remove(dir_ / "corres" / "shape1.vts");
  options.ground_truth = GroundTruthSource::kTemplate;
  EXPECT_FALSE(MakeSyntheticInitialMaps(dir_, options).ok());
}

}  // namespace
}  // namespace cmaps
