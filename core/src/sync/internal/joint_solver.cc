// Climbing, rounding and ICM for the joint optimisation (see joint_solver.h).
#include "sync/internal/joint_solver.h"

#include <algorithm>
#include <cmath>

#include "sync/internal/climbing.h"

namespace cmaps::sync_internal {

ClimbResult ClimbJoint(const JointProblem& problem, int max_iterations,
                       double relative_tolerance, std::vector<double>* x) {
  ClimbResult result;
  const int rows = problem.num_rows();
  const bool parallel = problem.num_slots() >= kJointParallelSlots;
  std::vector<double> gradient(problem.num_slots());
  problem.Gradient(*x, gradient);
  double objective = problem.ObjectiveFromGradient(*x, gradient);
  result.trace.push_back(objective);
  for (int it = 0; it < max_iterations; ++it) {
    // The growth transform of Baum and Sell (1968): for a polynomial with non-negative
    // coefficients on a product of simplices, F(x_new) >= F(x).
#pragma omp parallel for schedule(static, 256) if (parallel)
    for (int r = 0; r < rows; ++r) {
      const int begin = problem.row_begin(r);
      const size_t size = problem.row_end(r) - begin;
      BaumEagonStep(std::span<double>(x->data() + begin, size),
                    std::span<const double>(gradient.data() + begin, size), 1.0);
    }
    problem.Gradient(*x, gradient);
    const double next = problem.ObjectiveFromGradient(*x, gradient);
    result.trace.push_back(next);
    ++result.iterations;
    const bool converged = next - objective <= relative_tolerance * std::abs(objective);
    objective = next;
    if (converged) break;
  }
  return result;
}

std::vector<double> RoundJoint(const JointProblem& problem, std::span<const double> x) {
  std::vector<double> one_hot(problem.num_slots(), 0.0);
  for (int r = 0; r < problem.num_rows(); ++r) {
    const int begin = problem.row_begin(r);
    const int end = problem.row_end(r);
    if (begin == end) continue;
    int best = begin;
    for (int a = begin + 1; a < end; ++a) {
      if (x[a] > x[best]) best = a;
    }
    one_hot[best] = 1.0;
  }
  return one_hot;
}

IcmResult ImproveJointIcm(const JointProblem& problem, int max_sweeps,
                          std::vector<double>* one_hot) {
  IcmResult result;
  std::vector<double>& x = *one_hot;
  // F = const + sum_a x_a dF/dx_a over one row, the gradient not depending on the
  // row's own x (no pair inside a row): the best label of a row is its largest
  // gradient, and a move changes F by exactly the difference. The gradient is kept
  // exact by updating the partners of the two slots that change.
  std::vector<double> gradient(problem.num_slots());
  if (max_sweeps > 0) problem.Gradient(x, gradient);
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    ++result.sweeps;
    int changes = 0;
    for (int r = 0; r < problem.num_rows(); ++r) {
      const int begin = problem.row_begin(r);
      const int end = problem.row_end(r);
      if (end - begin < 2) continue;
      int current = begin;
      while (current < end && x[current] == 0.0) ++current;
      if (current == end) continue;
      int best = current;
      for (int a = begin; a < end; ++a) {
        if (gradient[a] > gradient[best]) best = a;
      }
      // A strict gain beyond rounding noise keeps the sweeps finite.
      const double gain = gradient[best] - gradient[current];
      if (best == current ||
          !(gain > 1e-12 * std::max(1.0, std::abs(gradient[current])))) {
        continue;
      }
      x[current] = 0.0;
      x[best] = 1.0;
      problem.AddPartners(current, -1.0, gradient);
      problem.AddPartners(best, 1.0, gradient);
      ++changes;
    }
    result.changes += changes;
    if (changes == 0) break;
  }
  return result;
}

}  // namespace cmaps::sync_internal
