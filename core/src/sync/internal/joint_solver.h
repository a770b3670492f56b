// The three steps that solve eq 13 on a JointProblem: climbing on the relaxation
// (Baum-Eagon growth transform), rounding each row to its argmax, and greedy coordinate
// ascent (ICM) on the exact discrete objective. All three never decrease F.
#ifndef CMAPS_SYNC_INTERNAL_JOINT_SOLVER_H_
#define CMAPS_SYNC_INTERNAL_JOINT_SOLVER_H_

#include <span>
#include <vector>

#include "sync/internal/joint_problem.h"

namespace cmaps::sync_internal {

struct ClimbResult {
  int iterations = 0;
  std::vector<double> trace;  // F(x_k), k = 0..iterations
};

// x <- x_a dF/dx_a / sum_{b in row} x_b dF/dx_b on every row at once (rows whose
// sum is 0 are left alone). Stops after max_iterations, or when F grows by at most
// relative_tolerance * F in one step. `x` holds a distribution per row.
ClimbResult ClimbJoint(const JointProblem& problem, int max_iterations,
                       double relative_tolerance, std::vector<double>* x);

// One-hot x: the largest entry of every non-empty row (ties: its first slot).
std::vector<double> RoundJoint(const JointProblem& problem, std::span<const double> x);

struct IcmResult {
  int sweeps = 0;   // sweeps run (the last one changes nothing unless max was hit)
  int changes = 0;  // rows that changed label
};

// Sweeps over the rows in order; each row takes the label with the largest exact gain
// given all others (F is linear in one row's x, as no pair lies inside a row), and
// moves only on a strict gain, so F never decreases and the sweeps terminate.
IcmResult ImproveJointIcm(const JointProblem& problem, int max_sweeps,
                          std::vector<double>* one_hot);

}  // namespace cmaps::sync_internal

#endif  // CMAPS_SYNC_INTERNAL_JOINT_SOLVER_H_
