# tests for tools/ (sanitizer support). Only a TSan build has the annotations to test.
if(CMAPS_TSAN)
  cmaps_cc_test(NAME tools_tsan_absl_sync_test SRCS tsan_absl_sync_test.cc
    DEPS gRPC::gpr absl::synchronization)
endif()
