// Wave and heat kernel signatures (see descriptors.h).
#include "cmaps/initial/descriptors.h"

#include <algorithm>
#include <cmath>

#include "cmaps/base/status_macros.h"

namespace cmaps {

absl::Status WksOptions::Validate() const {
  if (num_energies < 1 || num_energies > 10000) {
    return absl::InvalidArgumentError("num_energies must be in [1, 10000]");
  }
  if (!(variance > 0.0 && variance < 1e4)) {
    return absl::InvalidArgumentError("variance must be in (0, 1e4)");
  }
  return absl::OkStatus();
}

absl::StatusOr<Eigen::MatrixXd> WaveKernelSignature(const SpectralBasis& basis,
                                                    const WksOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int k = basis.size();
  if (k < 3) return absl::InvalidArgumentError("WKS needs at least 3 eigenpairs");
  const int m = k - 1;  // eigenpairs 1 .. k-1
  Eigen::VectorXd log_lambda(m);
  for (int i = 0; i < m; ++i) {
    log_lambda[i] = std::log(std::max(basis.eigenvalues[i + 1], 1e-12));
  }
  const double e_min = log_lambda.minCoeff(), e_max = log_lambda.maxCoeff();
  const int num_e = options.num_energies;
  const double sigma = std::max((e_max - e_min) * options.variance / num_e, 1e-6);
  const double lo = e_min + 2 * sigma, hi = std::max(lo, e_max - 2 * sigma);
  Eigen::MatrixXd g(m, num_e);  // g(k, e)
  for (int e = 0; e < num_e; ++e) {
    const double energy = num_e == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * e / (num_e - 1);
    double total = 0.0;
    for (int i = 0; i < m; ++i) {
      const double d = energy - log_lambda[i];
      g(i, e) = std::exp(-d * d / (2 * sigma * sigma));
      total += g(i, e);
    }
    if (total > 0) g.col(e) /= total;
  }
  const Eigen::MatrixXd squared =
      basis.eigenvectors.rightCols(m).array().square().matrix();
  return Eigen::MatrixXd(squared * g);
}

Eigen::MatrixXd HeatKernelSignature(const SpectralBasis& basis,
                                    const Eigen::VectorXd& times) {
  const int k = basis.size();
  if (k < 2) return Eigen::MatrixXd::Zero(basis.eigenvectors.rows(), times.size());
  const int m = k - 1;
  Eigen::MatrixXd g(m, times.size());
  for (Eigen::Index t = 0; t < times.size(); ++t) {
    for (int i = 0; i < m; ++i) g(i, t) = std::exp(-basis.eigenvalues[i + 1] * times[t]);
  }
  const Eigen::MatrixXd squared =
      basis.eigenvectors.rightCols(m).array().square().matrix();
  return squared * g;
}

}  // namespace cmaps
