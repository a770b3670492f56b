# cmaps::sync: soft maps by diffusion and sharpening (Sec. 3) and the joint
# optimisation (Sec. 4). Add new sources to SRCS; private helpers live in internal/.
cmaps_cc_library(
  NAME sync
  PCH eigen
  HDRS
    cmaps/sync/cycle_pruning.h
    cmaps/sync/diffusion.h
    cmaps/sync/joint_optimization.h
    cmaps/sync/sharpening.h
    cmaps/sync/correspondence_consistency.h
    cmaps/sync/permutation_synchronization.h
    cmaps/sync/anchor_extension.h
    cmaps/sync/sparse_initial_maps.h
  SRCS
    sharpening.cc
    cycle_pruning.cc
    diffusion.cc
    internal/neighbor_objective.cc
    joint_optimization.cc
    internal/joint_candidates.cc
    internal/joint_problem.cc
    internal/joint_solver.cc
    correspondence_consistency.cc
    permutation_synchronization.cc
    anchor_extension.cc
    sparse_initial_maps.cc
  DEPS
    cmaps::maps
    cmaps::shape
    Eigen3::Eigen
    absl::status
    absl::statusor
    absl::str_format
    OpenMP::OpenMP_CXX
)
