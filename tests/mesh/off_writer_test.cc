// WriteOff -> LoadMesh must give back the same doubles bit for bit (%.17g and exact
// decimal parsing) and the same faces.
#include "cmaps/mesh/off_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cmaps/mesh/mesh_io.h"
#include "testing/mesh_files.h"

namespace cmaps {
namespace {

TEST(OffWriterTest, RoundTripIsBitExact) {
  test::Soup soup = test::Tetrahedron();
  // Values with no short decimal form, extremes of magnitude, and a negative zero.
  soup.vertices[0] = {0.1, 1.0 / 3.0, -2.0 / 7.0};
  soup.vertices[1] = {1e-300, 123456789.123456789, -0.0};
  soup.vertices[2] = {std::nextafter(1.0, 2.0), std::numeric_limits<double>::min(),
                      5e-324};
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  soup.vertices[3] = {uniform(random), uniform(random) * 1e3, uniform(random) * 1e-3};
  const TriangleMesh mesh = test::ToMesh(soup, "round_trip");
  const auto path = test::TestDir() / "round_trip.off";
  ASSERT_TRUE(WriteOff(mesh, path).ok());

  absl::StatusOr<TriangleMesh> loaded = LoadMesh(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->name, "round_trip");
  test::ExpectMeshIs(*loaded, soup);
  EXPECT_TRUE(std::signbit(loaded->vertices(1, 2)));  // -0.0 stays -0.0
}

TEST(OffWriterTest, NoTemporaryFileLeftBehind) {
  const auto path = test::TestDir() / "cube.off";
  ASSERT_TRUE(WriteOff(test::ToMesh(test::UnitCubeTriangles()), path).ok());
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
}

TEST(OffWriterTest, UnwritableDirectoryIsAnError) {
  const auto path = test::TestDir() / "no_such_dir" / "x.off";
  const absl::Status status = WriteOff(test::ToMesh(test::Tetrahedron()), path);
  EXPECT_FALSE(status.ok());
}

}  // namespace
}  // namespace cmaps
