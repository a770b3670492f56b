// The climbing method of Leordeanu and Hebert (2006) for maximising a polynomial with
// non-negative coefficients over a product of (scaled) simplices: the Baum-Eagon growth
// transform, applied to every simplex from the same gradient,
//   x_a <- mass * x_a dF/dx_a / sum_{b in simplex} x_b dF/dx_b.
// Baum and Eagon (1967) and Baum and Sell (1968) show that F never decreases under
// this transform when it is applied to all simplices at once (a simultaneous, Jacobi
// style update), so callers may update simplices in parallel from one gradient. A
// simplex whose gradient vanishes on its support is left as it is: F restricted to the
// other simplices is still a polynomial with non-negative coefficients, so the
// guarantee holds for the rest.
//
// Shared by the sharpening (eq 7) and the joint optimisation (eq 13).
#ifndef CMAPS_SYNC_INTERNAL_CLIMBING_H_
#define CMAPS_SYNC_INTERNAL_CLIMBING_H_

#include <cmath>
#include <cstddef>
#include <span>

namespace cmaps::sync_internal {

// One growth-transform step on a single simplex {x >= 0, sum x = mass}. x[i] and
// gradient[i] belong to the same variable. Returns false (x unchanged) when
// sum x_b gradient_b is zero or not finite.
inline bool BaumEagonStep(std::span<double> x, std::span<const double> gradient,
                          double mass) {
  double denominator = 0.0;
  for (size_t i = 0; i < x.size(); ++i) denominator += x[i] * gradient[i];
  if (!(denominator > 0.0) || !std::isfinite(denominator)) return false;
  const double scale = mass / denominator;
  for (size_t i = 0; i < x.size(); ++i) x[i] *= gradient[i] * scale;
  return true;
}

// Same step when the gradient of variable i is gradient[index[i]] (the sharpening's
// flows share the gradient of the entry of C_hat they feed).
inline bool BaumEagonStepIndexed(std::span<double> x, std::span<const int> index,
                                 std::span<const double> gradient, double mass) {
  double denominator = 0.0;
  for (size_t i = 0; i < x.size(); ++i) denominator += x[i] * gradient[index[i]];
  if (!(denominator > 0.0) || !std::isfinite(denominator)) return false;
  const double scale = mass / denominator;
  for (size_t i = 0; i < x.size(); ++i) x[i] *= gradient[index[i]] * scale;
  return true;
}

// Sets the entries of one simplex below `floor` to zero and rescales the rest so that
// they again sum to `mass`; the largest entry is always kept. Returns the number of
// entries zeroed. This can lower F: callers must check F afterwards.
inline int PruneSimplex(std::span<double> x, double mass, double floor) {
  size_t largest = 0;
  for (size_t i = 1; i < x.size(); ++i) {
    if (x[i] > x[largest]) largest = i;
  }
  int zeroed = 0;
  double kept = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (i != largest && x[i] != 0.0 && x[i] < floor) {
      x[i] = 0.0;
      ++zeroed;
    }
    kept += x[i];
  }
  if (zeroed > 0 && kept > 0.0) {
    const double scale = mass / kept;
    for (double& value : x) value *= scale;
  }
  return zeroed;
}

}  // namespace cmaps::sync_internal

#endif  // CMAPS_SYNC_INTERNAL_CLIMBING_H_
