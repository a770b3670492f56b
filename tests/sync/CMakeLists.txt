# Tests for cmaps::sync, one binary per source file (tests/sync/<file>_test.cc).
cmaps_cc_test(NAME sync_sharpening_test SRCS sharpening_test.cc DEPS cmaps::sync)
cmaps_cc_test(NAME sync_joint_optimization_test SRCS joint_optimization_test.cc DEPS cmaps::testing cmaps::sync)
cmaps_cc_test(NAME sync_diffusion_test SRCS diffusion_test.cc DEPS cmaps::sync)
# Issue 13: sparse initial maps before the soft maps.
cmaps_cc_test(NAME sync_correspondence_consistency_test SRCS correspondence_consistency_test.cc DEPS cmaps::testing cmaps::sync)
cmaps_cc_test(NAME sync_permutation_synchronization_test SRCS permutation_synchronization_test.cc DEPS cmaps::testing cmaps::sync)
cmaps_cc_test(NAME sync_anchor_extension_test SRCS anchor_extension_test.cc DEPS cmaps::testing cmaps::sync)
cmaps_cc_test(NAME sync_sparse_initial_maps_test SRCS sparse_initial_maps_test.cc DEPS cmaps::testing cmaps::sync)
cmaps_cc_test(NAME sync_cycle_pruning_test SRCS cycle_pruning_test.cc DEPS cmaps::testing cmaps::sync)
