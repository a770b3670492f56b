// Functional map fitting and ZoomOut (see functional_map.h).
#include "cmaps/initial/functional_map.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

// h += alpha * kron(b, c), with b of size kt x kt and c of size ks x ks, in the index
// r = i + j ks of vec(P) (column-major P, ks by kt).
void AddKron(Eigen::MatrixXd& h, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
             double alpha) {
  const Eigen::Index ks = c.rows();
  for (Eigen::Index j2 = 0; j2 < b.cols(); ++j2) {
    for (Eigen::Index j = 0; j < b.rows(); ++j) {
      const double factor = alpha * b(j, j2);
      if (factor != 0.0) h.block(j * ks, j2 * ks, ks, ks).noalias() += factor * c;
    }
  }
}

// h += K + K^T, with K(i + j k, i2 + j2 k) = products(j + j2 k, i + i2 k).
void AddReorderedWithTranspose(Eigen::MatrixXd& h, const Eigen::MatrixXd& products,
                               int k) {
  for (int j2 = 0; j2 < k; ++j2) {
    for (int i2 = 0; i2 < k; ++i2) {
      for (int j = 0; j < k; ++j) {
        for (int i = 0; i < k; ++i) {
          const double v = products(j + j2 * k, i + i2 * k);
          h(i + j * k, i2 + j2 * k) += v;
          h(i2 + j2 * k, i + j * k) += v;
        }
      }
    }
  }
}

// One commutativity term |P X_T,d - s X_S,d P|^2 summed over d (see the header): its
// normal matrix is kron(sum X_T X_T^T, I) + kron(I, sum X_S^T X_S) - s (K + K^T), with
// K = sum_d kron(X_T,d, X_S,d).
struct CommutativityTerm {
  const std::vector<Eigen::MatrixXd>* source_ops;
  const std::vector<Eigen::MatrixXd>* target_ops;
  double sign = 1.0;
  double weight = 0.0;  // relative weight, before the trace scaling
};

// The sum over terms of weight * h_term / mean diag(h_term), added to `h`. The traces
// are known in closed form (tr kron(A, B) = tr A tr B), and all the K's come from one
// matrix product: K(i + j k, i2 + j2 k) = sum_d X_T,d(j, j2) X_S,d(i, i2) is the
// product of the k^2 x D matrices of vec(X_T,d) and vec(X_S,d), read in another order.
void AddCommutativityTerms(Eigen::MatrixXd& h, std::span<const CommutativityTerm> terms,
                           int k) {
  const int n = k * k;
  Eigen::MatrixXd tt = Eigen::MatrixXd::Zero(k, k), ss = Eigen::MatrixXd::Zero(k, k);
  int columns = 0;
  for (const CommutativityTerm& term : terms) {
    if (term.weight > 0) columns += static_cast<int>(term.source_ops->size());
  }
  Eigen::MatrixXd vt(n, columns), vs(n, columns);
  int column = 0;
  for (const CommutativityTerm& term : terms) {
    if (!(term.weight > 0)) continue;
    Eigen::MatrixXd term_tt = Eigen::MatrixXd::Zero(k, k);
    Eigen::MatrixXd term_ss = Eigen::MatrixXd::Zero(k, k);
    double cross_trace = 0.0;
    const int first = column;
    for (size_t d = 0; d < term.source_ops->size(); ++d, ++column) {
      const Eigen::MatrixXd xs = (*term.source_ops)[d].topLeftCorner(k, k);
      const Eigen::MatrixXd xt = (*term.target_ops)[d].topLeftCorner(k, k);
      term_tt.noalias() += xt * xt.transpose();
      term_ss.noalias() += xs.transpose() * xs;
      cross_trace += xt.trace() * xs.trace();
      vt.col(column) = Eigen::Map<const Eigen::VectorXd>(xt.data(), n);
      vs.col(column) = Eigen::Map<const Eigen::VectorXd>(xs.data(), n);
    }
    const double trace =
        k * (term_tt.trace() + term_ss.trace()) - 2 * term.sign * cross_trace;
    const double scale = trace > 0 ? term.weight * n / trace : 0.0;
    tt += scale * term_tt;
    ss += scale * term_ss;
    vs.middleCols(first, column - first) *= -term.sign * scale;
  }
  if (columns == 0) return;
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(k, k);
  AddKron(h, tt, identity, 1.0);
  AddKron(h, identity, ss, 1.0);
  AddReorderedWithTranspose(h, vt * vs.transpose(), k);
}

// weight * |P A_T - A_S|^2, scaled by the mean diagonal of its normal matrix
// kron(A_T A_T^T, I) (trace k tr(A_T A_T^T)): added to h, and vec(A_S A_T^T) to rhs.
void AddPreservationTerm(const Eigen::MatrixXd& as, const Eigen::MatrixXd& at,
                         double weight, Eigen::MatrixXd& h, Eigen::VectorXd& rhs) {
  const Eigen::Index k = at.rows(), n = k * k;
  const Eigen::MatrixXd aat = at * at.transpose();
  const double trace = static_cast<double>(k) * aat.trace();
  const double scale = trace > 0 ? weight * static_cast<double>(n) / trace : 0.0;
  AddKron(h, scale * aat, Eigen::MatrixXd::Identity(k, k), 1.0);
  const Eigen::MatrixXd r = as * at.transpose();
  rhs += scale * Eigen::Map<const Eigen::VectorXd>(r.data(), n);
}

// Unit-norm heat-kernel coefficients exp(-lambda_i t) phi_i(v), i < k, of each vertex
// at each time (see LandmarkPairs): k by (#vertices * #times).
Eigen::MatrixXd HeatKernelCoefficients(const ShapeSpectrum& spectrum,
                                       const std::vector<int>& vertices, int k,
                                       std::span<const double> times) {
  Eigen::MatrixXd out(k, static_cast<Eigen::Index>(vertices.size() * times.size()));
  const Eigen::ArrayXd lambda = spectrum.basis.eigenvalues.head(k).array();
  Eigen::Index column = 0;
  for (const double t : times) {
    const Eigen::ArrayXd decay = (-lambda * t).exp();
    for (const int v : vertices) {
      Eigen::VectorXd c =
          decay * spectrum.basis.eigenvectors.row(v).head(k).transpose().array();
      const double norm = c.norm();
      out.col(column++) = norm > 0 ? Eigen::VectorXd(c / norm) : c;
    }
  }
  return out;
}

absl::Status CheckLandmarks(const LandmarkPairs& landmarks, const ShapeSpectrum& source,
                            const ShapeSpectrum& target) {
  if (landmarks.source.size() != landmarks.target.size()) {
    return absl::InvalidArgumentError("landmark lists of different sizes");
  }
  const auto inside = [](const std::vector<int>& ids, const ShapeSpectrum& s) {
    return std::all_of(ids.begin(), ids.end(),
                       [&](int v) { return v >= 0 && v < s.basis.eigenvectors.rows(); });
  };
  if (!inside(landmarks.source, source) || !inside(landmarks.target, target)) {
    return absl::InvalidArgumentError("landmark vertex out of range");
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status FunctionalMapOptions::Validate() const {
  if (basis_size < 2 || basis_size > 200) {
    return absl::InvalidArgumentError("basis_size must be in [2, 200]");
  }
  for (double w : {descriptor_weight, laplacian_weight, commutativity_weight,
                   orientation_weight, landmark_weight}) {
    if (!(w >= 0.0 && std::isfinite(w))) {
      return absl::InvalidArgumentError("weights must be finite and >= 0");
    }
  }
  if (!(descriptor_weight > 0.0)) {
    return absl::InvalidArgumentError(
        "descriptor_weight must be > 0 (it fixes the scale)");
  }
  return absl::OkStatus();
}

absl::Status ZoomOutOptions::Validate() const {
  if (final_size < 2 || final_size > 2000) {
    return absl::InvalidArgumentError("final_size must be in [2, 2000]");
  }
  if (step < 1) return absl::InvalidArgumentError("step must be >= 1");
  return absl::OkStatus();
}

absl::StatusOr<Eigen::MatrixXd> FitFunctionalMap(const ShapeSpectrum& source,
                                                 const ShapeSpectrum& target,
                                                 const FunctionalMapOptions& options,
                                                 const LandmarkPairs& landmarks) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  CMAPS_RETURN_IF_ERROR(CheckLandmarks(landmarks, source, target));
  const int k =
      std::min({options.basis_size, source.operator_size(), target.operator_size()});
  if (source.descriptor_coefficients.cols() != target.descriptor_coefficients.cols() ||
      source.orientation_ops.size() != target.orientation_ops.size() ||
      source.multiplication_ops.size() != target.multiplication_ops.size()) {
    return absl::InvalidArgumentError("the two spectra have different descriptor counts");
  }
  if (k < 2) return absl::InvalidArgumentError("basis too small");
  const int n = k * k;
  const Eigen::MatrixXd as = source.descriptor_coefficients.topRows(k);
  const Eigen::MatrixXd at = target.descriptor_coefficients.topRows(k);

  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  AddPreservationTerm(as, at, options.descriptor_weight, h, rhs);
  const double lambda =
      0.5 * (source.basis.eigenvalues[k - 1] + target.basis.eigenvalues[k - 1]);
  if (!landmarks.empty() && options.landmark_weight > 0 && lambda > 0) {
    const double times[] = {1.0 / lambda, 4.0 / lambda};
    AddPreservationTerm(HeatKernelCoefficients(source, landmarks.source, k, times),
                        HeatKernelCoefficients(target, landmarks.target, k, times),
                        options.landmark_weight, h, rhs);
  }
  if (options.laplacian_weight > 0) {
    Eigen::VectorXd diag(n);
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i < k; ++i) {
        const double d = target.basis.eigenvalues[j] - source.basis.eigenvalues[i];
        diag[i + j * k] = d * d;
      }
    }
    const double mean = diag.mean();
    if (mean > 0) h.diagonal() += (options.laplacian_weight / mean) * diag;
  }
  const CommutativityTerm terms[] = {
      {&source.multiplication_ops, &target.multiplication_ops, 1.0,
       options.commutativity_weight},
      {&source.orientation_ops, &target.orientation_ops,
       options.orientation_reversing ? -1.0 : 1.0, options.orientation_weight}};
  AddCommutativityTerms(h, terms, k);
  h.diagonal().array() += 1e-9;
  // h is positive definite (a sum of Gram matrices plus the ridge): Cholesky, about
  // twice as fast as pivoted LDLT at k^2 = 900 unknowns; LDLT as the fallback.
  Eigen::VectorXd x;
  Eigen::LLT<Eigen::MatrixXd> llt(h);
  if (llt.info() == Eigen::Success) {
    x = llt.solve(rhs);
  } else {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(h);
    if (ldlt.info() != Eigen::Success)
      return absl::InternalError("functional map solve failed");
    x = ldlt.solve(rhs);
  }
  if (!x.allFinite())
    return absl::InternalError("functional map solve gave non-finite values");
  return Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(x.data(), k, k));
}

std::vector<int> NearestRows(const Eigen::MatrixXd& queries,
                             const Eigen::MatrixXd& points) {
  std::vector<int> out(queries.rows(), -1);
  if (points.rows() == 0) return out;
  const Eigen::VectorXd norms = points.rowwise().squaredNorm();
  constexpr Eigen::Index kChunk = 256;
  Eigen::MatrixXd scores;
  for (Eigen::Index start = 0; start < queries.rows(); start += kChunk) {
    const Eigen::Index m = std::min(kChunk, queries.rows() - start);
    scores.noalias() = points * queries.middleRows(start, m).transpose();  // n by m
    for (Eigen::Index q = 0; q < m; ++q) {
      Eigen::Index best = 0;
      (norms - 2.0 * scores.col(q)).minCoeff(&best);
      out[start + q] = static_cast<int>(best);
    }
  }
  return out;
}

std::vector<int> PointMapFromFunctionalMap(const ShapeSpectrum& source,
                                           const ShapeSpectrum& target,
                                           const Eigen::MatrixXd& p,
                                           std::span<const int> source_vertices,
                                           std::span<const int> target_vertices) {
  const Eigen::Index ks = p.rows(), kt = p.cols();
  Eigen::MatrixXd queries(source_vertices.size(), ks);
  for (size_t r = 0; r < source_vertices.size(); ++r) {
    queries.row(r) = source.basis.eigenvectors.row(source_vertices[r]).head(ks);
  }
  Eigen::MatrixXd points(target_vertices.size(), kt);
  for (size_t r = 0; r < target_vertices.size(); ++r) {
    points.row(r) = target.basis.eigenvectors.row(target_vertices[r]).head(kt);
  }
  // Adjoint form: Phi_S ~ Pi Phi_T P^T for an orthogonal P. Unlike comparing Phi_S P
  // with Phi_T, it does not pull points towards the nodal sets of target functions
  // that a least-squares P has shrunk (those the descriptors cannot resolve).
  const std::vector<int> nearest = NearestRows(queries, points * p.transpose());
  std::vector<int> out(nearest.size());
  for (size_t r = 0; r < nearest.size(); ++r) out[r] = target_vertices[nearest[r]];
  return out;
}

Eigen::MatrixXd FitFromCorrespondences(const ShapeSpectrum& source,
                                       const ShapeSpectrum& target, int k,
                                       std::span<const int> source_vertices,
                                       std::span<const int> target_vertices) {
  const Eigen::Index m = static_cast<Eigen::Index>(source_vertices.size());
  Eigen::MatrixXd x(m, k), y(m, k);
  for (Eigen::Index r = 0; r < m; ++r) {
    x.row(r) = source.basis.eigenvectors.row(source_vertices[r]).head(k);
    y.row(r) = target.basis.eigenvectors.row(target_vertices[r]).head(k);
  }
  Eigen::MatrixXd gram = x.transpose() * x;
  // A tiny ridge keeps the solve defined when the points cannot resolve all k
  // functions; relative to the Gram matrix's scale.
  gram.diagonal().array() += 1e-8 * gram.trace() / k;
  return Eigen::LDLT<Eigen::MatrixXd>(gram).solve(x.transpose() * y);
}

absl::StatusOr<Eigen::MatrixXd> ZoomOut(const ShapeSpectrum& source,
                                        const ShapeSpectrum& target,
                                        const Eigen::MatrixXd& initial,
                                        const ZoomOutOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int final_size =
      std::min({options.final_size, source.basis.size(), target.basis.size(),
                static_cast<int>(source.points.size())});
  Eigen::MatrixXd p = initial;
  int k = static_cast<int>(std::min(p.rows(), p.cols()));
  p = p.topLeftCorner(k, k).eval();
  while (k < final_size) {
    const std::vector<int> images =
        PointMapFromFunctionalMap(source, target, p, source.points, target.points);
    k = std::min(final_size, k + options.step);
    p = FitFromCorrespondences(source, target, k, source.points, images);
  }
  if (!p.allFinite()) return absl::InternalError("ZoomOut produced non-finite values");
  return p;
}

}  // namespace cmaps
