// Shift-invert Lanczos for the Laplacian eigenbasis (see spectral_basis.h).
#include "cmaps/initial/spectral_basis.h"

#include <Spectra/SymEigsShiftSolver.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <exception>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

// Spectra's shift-solve operator, y = (A - sigma I)^-1 x, over a sparse LDLT (Spectra's
// own SparseSymShiftSolve uses SparseLU, several times slower on these matrices).
class LdltShiftSolve {
 public:
  using Scalar = double;
  explicit LdltShiftSolve(const Eigen::SparseMatrix<double>& a) : a_(a) {}
  Eigen::Index rows() const { return a_.rows(); }
  Eigen::Index cols() const { return a_.cols(); }
  void set_shift(const double& sigma) {
    Eigen::SparseMatrix<double> identity(a_.rows(), a_.cols());
    identity.setIdentity();
    solver_.compute(a_ - sigma * identity);
    ok_ = solver_.info() == Eigen::Success;
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, a_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, a_.rows());
    if (!ok_) {
      y.setZero();
      return;
    }
    y.noalias() = solver_.solve(x);
  }
  bool ok() const { return ok_; }

 private:
  const Eigen::SparseMatrix<double>& a_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
  bool ok_ = false;
};

}  // namespace

absl::Status EigenOptions::Validate() const {
  if (num_eigenpairs < 1 || num_eigenpairs > 2000) {
    return absl::InvalidArgumentError("num_eigenpairs must be in [1, 2000]");
  }
  if (!(shift < 0.0 && shift > -1e3)) {
    return absl::InvalidArgumentError("shift must be in (-1000, 0)");
  }
  if (max_iterations < 1)
    return absl::InvalidArgumentError("max_iterations must be >= 1");
  if (!(tolerance > 0.0 && tolerance < 1e-2)) {
    return absl::InvalidArgumentError("tolerance must be in (0, 0.01)");
  }
  return absl::OkStatus();
}

absl::StatusOr<SpectralBasis> ComputeSpectralBasis(const CotanLaplacian& laplacian,
                                                   const EigenOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const auto start = std::chrono::steady_clock::now();
  const int n = laplacian.num_vertices();
  if (n < 3 || laplacian.stiffness.rows() != n || laplacian.mass.size() != n) {
    return absl::InvalidArgumentError("laplacian too small or inconsistent");
  }
  const int k = std::min(options.num_eigenpairs, n - 2);
  const Eigen::VectorXd inv_sqrt_mass = laplacian.mass.cwiseSqrt().cwiseInverse();
  Eigen::SparseMatrix<double> a =
      inv_sqrt_mass.asDiagonal() * laplacian.stiffness * inv_sqrt_mass.asDiagonal();
  a.makeCompressed();
  const int ncv = std::min(n, std::max(2 * k + 1, k + 20));

  SpectralBasis out;
  LdltShiftSolve op(a);
  try {
    Spectra::SymEigsShiftSolver<LdltShiftSolve> eigs(op, k, ncv, options.shift);
    if (!op.ok())
      return absl::InternalError("LDLT factorisation of the Laplacian failed");
    // A fixed pseudo-random start vector (reproducible results). It must not be
    // smooth or symmetric: Lanczos cannot find more vectors of a repeated eigenvalue
    // than its start vector has components in that eigenspace (round-off aside).
    Eigen::VectorXd init(n);
    uint64_t state = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < n; ++i) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      init[i] = static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
    }
    eigs.init(init.data());
    const Eigen::Index converged =
        eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations,
                     options.tolerance, Spectra::SortRule::SmallestAlge);
    if (eigs.info() != Spectra::CompInfo::Successful) {
      return absl::InternalError(absl::StrCat("Lanczos did not converge: ", converged,
                                              " of ", k, " eigenpairs"));
    }
    out.num_converged = static_cast<int>(converged);
    out.eigenvalues = eigs.eigenvalues();
    out.eigenvectors = inv_sqrt_mass.asDiagonal() * eigs.eigenvectors();
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("eigensolver failed: ", e.what()));
  }
  // Spectra returns SmallestAlge first; make sure of ascending order anyway.
  std::vector<int> order(out.eigenvalues.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return out.eigenvalues[x] < out.eigenvalues[y]; });
  Eigen::VectorXd values(order.size());
  Eigen::MatrixXd vectors(n, order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    values[i] = out.eigenvalues[order[i]];
    vectors.col(i) = out.eigenvectors.col(order[i]);
  }
  // Fix each eigenvector's sign (the largest-magnitude entry positive) so that results
  // are reproducible; the matcher does not rely on it.
  for (Eigen::Index j = 0; j < vectors.cols(); ++j) {
    Eigen::Index arg = 0;
    vectors.col(j).cwiseAbs().maxCoeff(&arg);
    if (vectors(arg, j) < 0) vectors.col(j) *= -1.0;
  }
  out.eigenvalues = std::move(values);
  out.eigenvectors = std::move(vectors);
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace cmaps
