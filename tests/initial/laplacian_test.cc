// Checks of the cotangent Laplacian and its eigenbasis against analytic answers:
// the unit sphere (l(l+1) with multiplicity 2l+1), the unit square with natural
// boundary conditions (pi^2 (m^2 + n^2)), linear precision on a flat grid.
#include "cmaps/initial/laplacian.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "cmaps/initial/spectral_basis.h"
#include "testing/meshes.h"

namespace cmaps {
namespace {

// n x n squares on [0, 1]^2, each split along a diagonal (alternating).
TriangleMesh Grid(int n) {
  TriangleMesh mesh;
  mesh.name = "grid";
  mesh.vertices.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i)
      mesh.vertices.row(j * (n + 1) + i) << 1.0 * i / n, 1.0 * j / n, 0;
  }
  mesh.faces.resize(2 * n * n, 3);
  int f = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      if ((i + j) % 2 == 0) {
        mesh.faces.row(f++) << a, b, d;
        mesh.faces.row(f++) << a, d, c;
      } else {
        mesh.faces.row(f++) << a, b, c;
        mesh.faces.row(f++) << b, d, c;
      }
    }
  }
  return mesh;
}

TEST(LaplacianTest, DefaultsValidate) {
  EXPECT_TRUE(LaplacianOptions().Validate().ok());
  EXPECT_TRUE(EigenOptions().Validate().ok());
  LaplacianOptions bad;
  bad.cot_clamp = 0;
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(LaplacianTest, SymmetricPsdAndAnnihilatesConstants) {
  auto lap = BuildCotanLaplacian(test::OctahedronSphere(2));
  ASSERT_TRUE(lap.ok()) << lap.status();
  const Eigen::MatrixXd w = Eigen::MatrixXd(lap->stiffness);
  EXPECT_LT((w - w.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((w * Eigen::VectorXd::Ones(w.rows())).cwiseAbs().maxCoeff(), 1e-10);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(w);
  // Delta = -M^-1 W is then negative semi-definite.
  EXPECT_GT(solver.eigenvalues().minCoeff(), -1e-10);
  EXPECT_NEAR(lap->mass.sum(), 1.0, 1e-12);
}

TEST(LaplacianTest, LinearPrecisionOnFlatGrid) {
  const TriangleMesh grid = Grid(8);
  auto lap = BuildCotanLaplacian(grid);
  ASSERT_TRUE(lap.ok()) << lap.status();
  // f = 2x - 3y is harmonic: W f vanishes at every interior vertex.
  Eigen::VectorXd f(lap->num_vertices());
  for (int c = 0; c < lap->num_vertices(); ++c) {
    const auto p = grid.vertices.row(lap->component_vertices[c]);
    f[c] = 2 * p.x() - 3 * p.y();
  }
  const Eigen::VectorXd wf = lap->stiffness * f;
  for (int c = 0; c < lap->num_vertices(); ++c) {
    const auto p = grid.vertices.row(lap->component_vertices[c]);
    if (p.x() > 0 && p.x() < 1 && p.y() > 0 && p.y() < 1) {
      EXPECT_NEAR(wf[c], 0.0, 1e-12);
    }
  }
  // Dirichlet energy of f: integral of |grad f|^2 = 13 (on the unit square).
  EXPECT_NEAR(f.dot(lap->stiffness * f), 13.0, 1e-9);
}

TEST(LaplacianTest, SquareNeumannEigenvalues) {
  auto lap = BuildCotanLaplacian(Grid(40));
  ASSERT_TRUE(lap.ok());
  EigenOptions options;
  options.num_eigenpairs = 6;
  auto basis = ComputeSpectralBasis(*lap, options);
  ASSERT_TRUE(basis.ok()) << basis.status();
  const double pi2 = std::numbers::pi * std::numbers::pi;
  const double expected[6] = {0, pi2, pi2, 2 * pi2, 4 * pi2, 4 * pi2};
  EXPECT_NEAR(basis->eigenvalues[0], 0.0, 1e-6);
  for (int i = 1; i < 6; ++i) {
    EXPECT_NEAR(basis->eigenvalues[i] / expected[i], 1.0, 0.01) << i;
  }
}

TEST(LaplacianTest, UnitSphereEigenvaluesWithMultiplicities) {
  auto lap = BuildCotanLaplacian(test::OctahedronSphere(5));  // 4098 vertices
  ASSERT_TRUE(lap.ok());
  EigenOptions options;
  options.num_eigenpairs = 25;  // l = 0..4: 1 + 3 + 5 + 7 + 9
  auto basis = ComputeSpectralBasis(*lap, options);
  ASSERT_TRUE(basis.ok()) << basis.status();
  ASSERT_EQ(basis->size(), 25);
  // The basis is of the unit-area shape; back to the unit sphere's units. The
  // discretisation error is O(h^2): 1.5% at l = 4 with 1026 vertices, 0.4% here.
  int index = 0;
  for (int l = 0; l <= 4; ++l) {
    for (int m = 0; m < 2 * l + 1; ++m, ++index) {
      const double value = basis->eigenvalues[index] / lap->area;
      if (l == 0) {  // the constant
        EXPECT_NEAR(value, 0.0, 1e-6);
      } else {
        EXPECT_NEAR(value / (l * (l + 1)), 1.0, 0.01) << "l=" << l << " index " << index;
      }
    }
  }
  // M-orthonormal.
  const Eigen::MatrixXd gram =
      basis->eigenvectors.transpose() * lap->mass.asDiagonal() * basis->eigenvectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(25, 25)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(LaplacianTest, MirroredMeshIsTurnedOutward) {
  TriangleMesh mirrored = test::OctahedronSphere(2);
  mirrored.vertices.col(0) *= -1.0;  // faces now wind inward
  auto lap = BuildCotanLaplacian(mirrored);
  ASSERT_TRUE(lap.ok());
  EXPECT_TRUE(lap->summary.globally_flipped);
  for (Eigen::Index f = 0; f < lap->faces.rows(); ++f) {
    const Eigen::Vector3d a = lap->vertices.row(lap->faces(f, 0));
    const Eigen::Vector3d b = lap->vertices.row(lap->faces(f, 1));
    const Eigen::Vector3d c = lap->vertices.row(lap->faces(f, 2));
    ASSERT_GT((b - a).cross(c - a).dot(a + b + c), 0.0) << f;
  }
}

TEST(LaplacianTest, InconsistentWindingIsRepaired) {
  TriangleMesh sphere = test::OctahedronSphere(2);
  for (int f = 0; f < sphere.num_faces(); f += 3) {
    std::swap(sphere.faces(f, 1), sphere.faces(f, 2));
  }
  auto lap = BuildCotanLaplacian(sphere);
  ASSERT_TRUE(lap.ok());
  EXPECT_GT(lap->summary.num_faces_reoriented, 0);
  for (Eigen::Index f = 0; f < lap->faces.rows(); ++f) {
    const Eigen::Vector3d a = lap->vertices.row(lap->faces(f, 0));
    const Eigen::Vector3d b = lap->vertices.row(lap->faces(f, 1));
    const Eigen::Vector3d c = lap->vertices.row(lap->faces(f, 2));
    ASSERT_GT((b - a).cross(c - a).dot(a + b + c), 0.0) << f;
  }
}

TEST(LaplacianTest, DegenerateFacesAndSmallComponentsAreLeftOut) {
  TriangleMesh mesh = test::OctahedronSphere(2);
  const int n = mesh.num_vertices();
  // A far, tiny triangle (a second component) and two degenerate faces.
  mesh.vertices.conservativeResize(n + 3, 3);
  mesh.vertices.row(n) << 10, 10, 10;
  mesh.vertices.row(n + 1) << 10.1, 10, 10;
  mesh.vertices.row(n + 2) << 10, 10.1, 10;
  const int f = mesh.num_faces();
  mesh.faces.conservativeResize(f + 3, 3);
  mesh.faces.row(f) << n, n + 1, n + 2;
  mesh.faces.row(f + 1) << 0, 0, 1;
  mesh.faces.row(f + 2) << 0, 2, 0;
  auto lap = BuildCotanLaplacian(mesh);
  ASSERT_TRUE(lap.ok());
  EXPECT_EQ(lap->num_vertices(), n);
  EXPECT_EQ(lap->summary.num_components, 2);
  EXPECT_EQ(lap->summary.num_degenerate_faces, 2);
  EXPECT_EQ(lap->vertex_to_component[n], -1);
  EXPECT_TRUE(lap->stiffness.toDense().allFinite());
}

TEST(LaplacianTest, RejectsBadInput) {
  TriangleMesh mesh = test::OctahedronSphere(1);
  mesh.faces(0, 0) = 1000;
  EXPECT_EQ(BuildCotanLaplacian(mesh).status().code(),
            absl::StatusCode::kInvalidArgument);
  TriangleMesh nan = test::OctahedronSphere(1);
  nan.vertices(0, 0) = std::nan("");
  EXPECT_FALSE(BuildCotanLaplacian(nan).ok());
  EXPECT_FALSE(BuildCotanLaplacian(TriangleMesh{}).ok());
}

}  // namespace
}  // namespace cmaps
