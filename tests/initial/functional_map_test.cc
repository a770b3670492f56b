// FitFunctionalMap against a dense least-squares solve built term by term from the
// energy's definition (functional_map.h): every term's residual is applied to each unit
// matrix E_ab to form its design matrix A, its normal matrix is A^T A, scaled by its
// mean diagonal, and the system is solved by a pivoted QR. No Kronecker identity of
// the implementation is used.
#include "cmaps/initial/functional_map.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <functional>
#include <random>
#include <vector>

namespace cmaps {
namespace {

Eigen::MatrixXd Random(int rows, int cols, std::mt19937& random) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) m(r, c) = normal(random);
  }
  return m;
}

// A spectrum with random descriptors and operators of size `size` (only what the fit
// reads: eigenvalues, descriptor coefficients and the two operator families).
ShapeSpectrum RandomSpectrum(int size, int descriptors, std::mt19937& random) {
  ShapeSpectrum out;
  std::uniform_real_distribution<double> uniform(0.0, 50.0);
  out.basis.eigenvalues.resize(size);
  for (int i = 0; i < size; ++i) out.basis.eigenvalues[i] = uniform(random);
  std::sort(out.basis.eigenvalues.begin(), out.basis.eigenvalues.end());
  out.descriptor_coefficients = Random(size, descriptors, random);
  for (int d = 0; d < descriptors; ++d) {
    out.multiplication_ops.push_back(Random(size, size, random));
    out.orientation_ops.push_back(Random(size, size, random));
  }
  return out;
}

// Gives `s` M-orthonormal eigenvectors on `vertices` points with a random lumped mass
// (only the landmark term reads them): random vectors, orthonormalised in M.
void AddRandomBasis(ShapeSpectrum& s, int vertices, std::mt19937& random) {
  const int size = static_cast<int>(s.basis.eigenvalues.size());
  std::uniform_real_distribution<double> uniform(0.5, 1.5);
  s.laplacian.mass.resize(vertices);
  for (int v = 0; v < vertices; ++v) s.laplacian.mass[v] = uniform(random) / vertices;
  const Eigen::MatrixXd raw = Random(vertices, size, random);
  const Eigen::MatrixXd gram = raw.transpose() * s.laplacian.mass.asDiagonal() * raw;
  const Eigen::MatrixXd r = gram.llt().matrixU();
  s.basis.eigenvectors = raw * r.inverse();  // Phi^T M Phi = I
}

// The heat kernel k_t(v, .) as a function on the points (the full basis), projected
// onto the first k basis functions with the mass matrix, scaled to unit norm.
Eigen::VectorXd ProjectedHeatKernel(const ShapeSpectrum& s, int v, int k, double t) {
  const Eigen::MatrixXd& phi = s.basis.eigenvectors;
  const Eigen::VectorXd decay = (-s.basis.eigenvalues.array() * t).exp();
  const Eigen::VectorXd kernel = phi * decay.cwiseProduct(phi.row(v).transpose());
  const Eigen::VectorXd c =
      phi.leftCols(k).transpose() * s.laplacian.mass.asDiagonal() * kernel;
  return c / c.norm();
}

using Residual = std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>;

// Design matrix of a linear residual P -> R(P) (k x k to any size), column r = vec R(E)
// for the unit matrix E of vec index r; `offset` = R(0) for affine residuals.
Eigen::MatrixXd Design(const Residual& residual, int k, const Eigen::MatrixXd& offset) {
  const int n = k * k;
  Eigen::MatrixXd a(offset.size(), n);
  for (int r = 0; r < n; ++r) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(k, k);
    e(r % k, r / k) = 1.0;
    const Eigen::MatrixXd value = residual(e) - offset;
    a.col(r) = Eigen::Map<const Eigen::VectorXd>(value.data(), value.size());
  }
  return a;
}

Eigen::MatrixXd BruteForceFit(const ShapeSpectrum& s, const ShapeSpectrum& t, int k,
                              const FunctionalMapOptions& o,
                              const LandmarkPairs& landmarks = {}) {
  const int n = k * k;
  const double sign = o.orientation_reversing ? -1.0 : 1.0;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  // Adds weight * |A x - b|^2 / mean diag(A^T A) to the normal equations.
  const auto add = [&](const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                       double weight) {
    if (weight <= 0) return;
    const Eigen::MatrixXd normal = a.transpose() * a;
    const double scale = weight / (normal.trace() / n);
    h += scale * normal;
    rhs += scale * a.transpose() * b;
  };
  const Eigen::MatrixXd as = s.descriptor_coefficients.topRows(k);
  const Eigen::MatrixXd at = t.descriptor_coefficients.topRows(k);
  {
    const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(k, as.cols());
    const Residual r = [&](const Eigen::MatrixXd& p) -> Eigen::MatrixXd {
      return p * at;
    };
    add(Design(r, k, zero), Eigen::Map<const Eigen::VectorXd>(as.data(), as.size()),
        o.descriptor_weight);
  }
  {
    const Residual r = [&](const Eigen::MatrixXd& p) -> Eigen::MatrixXd {
      Eigen::MatrixXd out(k, k);
      for (int j = 0; j < k; ++j) {
        for (int i = 0; i < k; ++i) {
          out(i, j) = p(i, j) * (t.basis.eigenvalues[j] - s.basis.eigenvalues[i]);
        }
      }
      return out;
    };
    add(Design(r, k, Eigen::MatrixXd::Zero(k, k)), Eigen::VectorXd::Zero(n * 1),
        o.laplacian_weight);
  }
  const auto commutativity = [&](const std::vector<Eigen::MatrixXd>& so,
                                 const std::vector<Eigen::MatrixXd>& to, double sgn,
                                 double weight) {
    const int d = static_cast<int>(so.size());
    const Residual r = [&](const Eigen::MatrixXd& p) -> Eigen::MatrixXd {
      Eigen::MatrixXd out(k, k * d);  // the D residuals side by side
      for (int i = 0; i < d; ++i) {
        out.middleCols(i * k, k) =
            p * to[i].topLeftCorner(k, k) - sgn * so[i].topLeftCorner(k, k) * p;
      }
      return out;
    };
    add(Design(r, k, Eigen::MatrixXd::Zero(k, k * d)), Eigen::VectorXd::Zero(k * k * d),
        weight);
  };
  commutativity(s.multiplication_ops, t.multiplication_ops, 1.0, o.commutativity_weight);
  commutativity(s.orientation_ops, t.orientation_ops, sign, o.orientation_weight);
  if (!landmarks.empty()) {  // |P H_T - H_S|^2, heat kernels at t = 1 and 4 / lambda
    const double lambda = 0.5 * (s.basis.eigenvalues[k - 1] + t.basis.eigenvalues[k - 1]);
    const int m = static_cast<int>(landmarks.source.size());
    Eigen::MatrixXd hs(k, 2 * m), ht(k, 2 * m);
    for (int c = 0; c < 2 * m; ++c) {
      const double time = (c < m ? 1.0 : 4.0) / lambda;
      hs.col(c) = ProjectedHeatKernel(s, landmarks.source[c % m], k, time);
      ht.col(c) = ProjectedHeatKernel(t, landmarks.target[c % m], k, time);
    }
    const Residual r = [&](const Eigen::MatrixXd& p) -> Eigen::MatrixXd {
      return p * ht;
    };
    add(Design(r, k, Eigen::MatrixXd::Zero(k, 2 * m)),
        Eigen::Map<const Eigen::VectorXd>(hs.data(), hs.size()), o.landmark_weight);
  }
  h.diagonal().array() += 1e-9;
  const Eigen::VectorXd x = h.colPivHouseholderQr().solve(rhs);
  return Eigen::Map<const Eigen::MatrixXd>(x.data(), k, k);
}

TEST(FunctionalMapTest, FitEqualsADenseLeastSquaresSolveOfTheEnergy) {
  std::mt19937 random(7);
  const ShapeSpectrum s = RandomSpectrum(8, 10, random);  // D > k: determined
  const ShapeSpectrum t = RandomSpectrum(8, 10, random);
  for (const bool reversing : {false, true}) {
    for (const auto& [wl, wc, wo] :
         {std::tuple{1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}, {0.5, 0.0, 2.0}, {0.0, 3.0, 0.0}}) {
      FunctionalMapOptions options;
      options.basis_size = 6;  // below the operators' size 8: the leading blocks
      options.laplacian_weight = wl;
      options.commutativity_weight = wc;
      options.orientation_weight = wo;
      options.orientation_reversing = reversing;
      const absl::StatusOr<Eigen::MatrixXd> p = FitFunctionalMap(s, t, options);
      ASSERT_TRUE(p.ok()) << p.status();
      const Eigen::MatrixXd expected = BruteForceFit(s, t, 6, options);
      ASSERT_EQ(p->rows(), 6);
      EXPECT_LT((*p - expected).cwiseAbs().maxCoeff(),
                1e-9 * expected.cwiseAbs().maxCoeff())
          << "weights " << wl << " " << wc << " " << wo << " reversing " << reversing;
    }
  }
}

TEST(FunctionalMapTest, FitWithLandmarksEqualsADenseLeastSquaresSolve) {
  std::mt19937 random(11);
  ShapeSpectrum s = RandomSpectrum(8, 3, random);  // D < k: the landmarks determine P
  ShapeSpectrum t = RandomSpectrum(8, 3, random);
  AddRandomBasis(s, 40, random);
  AddRandomBasis(t, 40, random);
  const LandmarkPairs landmarks{{0, 5, 9, 17, 33}, {3, 5, 21, 30, 39}};
  for (const double weight : {1.0, 10.0}) {
    FunctionalMapOptions options;
    options.basis_size = 6;
    options.landmark_weight = weight;
    const absl::StatusOr<Eigen::MatrixXd> p = FitFunctionalMap(s, t, options, landmarks);
    ASSERT_TRUE(p.ok()) << p.status();
    const Eigen::MatrixXd expected = BruteForceFit(s, t, 6, options, landmarks);
    EXPECT_LT((*p - expected).cwiseAbs().maxCoeff(),
              1e-8 * expected.cwiseAbs().maxCoeff())
        << "landmark weight " << weight;
    // The landmarks change the answer (the test would pass without the term otherwise).
    const Eigen::MatrixXd without = *FitFunctionalMap(s, t, options);
    EXPECT_GT((*p - without).cwiseAbs().maxCoeff(), 1e-3 * without.cwiseAbs().maxCoeff());
  }
}

TEST(FunctionalMapTest, FitRefusesLandmarksOutOfRange) {
  std::mt19937 random(13);
  ShapeSpectrum s = RandomSpectrum(6, 4, random);
  ShapeSpectrum t = RandomSpectrum(6, 4, random);
  AddRandomBasis(s, 10, random);
  AddRandomBasis(t, 10, random);
  EXPECT_EQ(FitFunctionalMap(s, t, {}, LandmarkPairs{{0, 10}, {1, 2}}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(FitFunctionalMap(s, t, {}, LandmarkPairs{{0, 1}, {1}}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(FitFunctionalMap(s, t, {}, LandmarkPairs{{0, 9}, {9, 0}}).ok());
}

TEST(FunctionalMapTest, FitRefusesSpectraWithDifferentOperatorCounts) {
  std::mt19937 random(9);
  const ShapeSpectrum s = RandomSpectrum(6, 4, random);
  ShapeSpectrum t = RandomSpectrum(6, 4, random);
  t.multiplication_ops.pop_back();
  EXPECT_EQ(FitFunctionalMap(s, t, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cmaps
