// The first K eigenpairs of the generalised problem W phi = lambda M phi of a cotangent
// Laplacian (laplacian.h): the Laplace-Beltrami eigenbasis in which functional maps are
// written (Ovsjanikov et al. 2012). Computed once per shape.
//
// Method: the problem is made standard and symmetric, A = M^-1/2 W M^-1/2 (M is
// diagonal), and solved by Spectra's Lanczos solver in shift-invert mode around a
// small negative shift: each Lanczos step is one solve with a sparse LDLT factorisation
// of A - shift I (positive definite, factorised once). phi = M^-1/2 psi is then
// M-orthonormal: Phi^T M Phi = I.
#ifndef CMAPS_INITIAL_SPECTRAL_BASIS_H_
#define CMAPS_INITIAL_SPECTRAL_BASIS_H_

#include <Eigen/Core>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/initial/laplacian.h"

namespace cmaps {

struct EigenOptions {
  int num_eigenpairs = 100;  // K; clamped to #Vc - 1
  // Shift of shift-invert mode, in units of 1 / area (eigenvalues of the unit-area
  // shape: about 25 for the second one of a sphere, thousands at K = 100).
  double shift = -1e-2;
  int max_iterations = 1000;  // Lanczos restarts
  double tolerance = 1e-8;    // Spectra's relative tolerance
  absl::Status Validate() const;
};

struct SpectralBasis {
  Eigen::VectorXd eigenvalues;   // K, ascending, >= 0 up to round-off, unit-area units
  Eigen::MatrixXd eigenvectors;  // #Vc by K, M-orthonormal; column 0 is constant
  double seconds = 0.0;          // wall time of factorisation + Lanczos
  int num_converged = 0;

  int size() const { return static_cast<int>(eigenvalues.size()); }
};

// Fails (Internal) when the factorisation fails or Lanczos does not converge;
// (InvalidArgument) on bad options.
absl::StatusOr<SpectralBasis> ComputeSpectralBasis(const CotanLaplacian& laplacian,
                                                   const EigenOptions& options = {});

}  // namespace cmaps

#endif  // CMAPS_INITIAL_SPECTRAL_BASIS_H_
