// Intrinsic point descriptors from a Laplacian eigenbasis: the wave kernel signature
// (Aubry, Schlickewei, Cremers 2011) and the heat kernel signature (Sun, Ovsjanikov,
// Guibas 2009). Both depend only on eigenvalues and squared eigenfunctions, so they are
// unchanged by rigid motions, by the sign of the eigenvectors and (the basis being of
// the unit-area shape) by uniform scaling.
#ifndef CMAPS_INITIAL_DESCRIPTORS_H_
#define CMAPS_INITIAL_DESCRIPTORS_H_

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/initial/spectral_basis.h"

namespace cmaps {

struct WksOptions {
  int num_energies = 100;  // E log-energies, evenly spaced
  // Width of each energy band, in multiples of the spacing of the log-energy range
  // (Aubry et al. use 6 or 7); the range is shrunk by 2 sigma at both ends.
  double variance = 6.0;
  absl::Status Validate() const;
};

// #Vc by E: WKS(x, e) = sum_k phi_k(x)^2 g_k(e) / sum_k g_k(e), with
// g_k(e) = exp(-(e - log lambda_k)^2 / (2 sigma^2)), over eigenpairs k >= 1 (the
// constant eigenfunction carries no information). Fails when the basis has fewer than
// 3 eigenpairs.
absl::StatusOr<Eigen::MatrixXd> WaveKernelSignature(const SpectralBasis& basis,
                                                    const WksOptions& options = {});

// #Vc by times.size(): HKS(x, t) = sum_k exp(-lambda_k t) phi_k(x)^2 (unit-area time
// units), k >= 1.
Eigen::MatrixXd HeatKernelSignature(const SpectralBasis& basis,
                                    const Eigen::VectorXd& times);

}  // namespace cmaps

#endif  // CMAPS_INITIAL_DESCRIPTORS_H_
