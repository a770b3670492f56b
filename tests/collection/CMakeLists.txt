# tests for cmaps::collection (internal pieces are reached through core/src)
cmaps_cc_test(NAME collection_default_collection_test SRCS default_collection_test.cc
  DEPS cmaps::collection cmaps::eval cmaps::mesh)
cmaps_cc_test(NAME collection_icosphere_test SRCS icosphere_test.cc DEPS cmaps::collection)
cmaps_cc_test(NAME collection_figure_test SRCS figure_test.cc DEPS cmaps::collection)
cmaps_cc_test(NAME collection_pose_test SRCS pose_test.cc DEPS cmaps::collection)
cmaps_cc_test(NAME collection_random_test SRCS random_test.cc DEPS cmaps::collection)
cmaps_cc_test(NAME collection_sphere_remesher_test SRCS sphere_remesher_test.cc
  DEPS cmaps::collection)
cmaps_cc_test(NAME collection_evaluation_on_collection_test
  SRCS evaluation_on_collection_test.cc DEPS cmaps::collection cmaps::eval cmaps::mesh)
