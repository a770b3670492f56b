# Tests for cmaps::sync, one binary per source file (tests/sync/<file>_test.cc).
cmaps_cc_test(NAME sync_sharpening_test SRCS sharpening_test.cc DEPS cmaps::sync)
cmaps_cc_test(NAME sync_joint_optimization_test SRCS joint_optimization_test.cc DEPS cmaps::testing cmaps::sync)
cmaps_cc_test(NAME sync_diffusion_test SRCS diffusion_test.cc DEPS cmaps::sync)
