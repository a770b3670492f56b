# cmaps::testing: the one test-support library (namespace cmaps::test, never a
# namespace that hides GoogleTest's ::testing). Included as "testing/<file>.h".
#   meshes.h              meshes built in code (spheres, plane, cylinder, rigid motions);
#                         header-only, also used by bench/preprocess_bench
#   mesh_files.h          polygon soups, independent writers of every format, per-test
#                         files, the reader tests' LoadBytes / ExpectRefused
#   initial_shapes.h      the symmetric blob and its moved copies (initial/ tests)
#   small_spectra.h       spectrum and matcher options small enough for tests
#   network_collections.h synthetic collections and base maps (network/ tests; its
#                         ShapeFromPoints also in bench/network_instance.h)
#   joint_instances.h     random joint-optimisation instances and brute force (sync/)
#   command_runner.h      a binary run through the shell, bounded; its output and files
#   fifo.h                ReadFromFifo: a reader given a FIFO must refuse it promptly
#   sanitizers.h          which sanitizer the test was built with; the deadline scale
#   nearest_rows_reference.h  random rows and the brute-force nearest row (initial/)
# initial_shapes.h, network_collections.h and joint_instances.h are header-only and
# need the library of their area, which the tests that include them link anyway;
# sanitizers.h is header-only and needs nothing; nearest_rows_reference.h is header-only
# and needs cmaps::initial, as small_spectra.h does.
cmaps_cc_library(
  NAME testing
  PCH eigen
  INCLUDE_DIR ${PROJECT_SOURCE_DIR}/tests
  HDRS
    testing/meshes.h
    testing/mesh_files.h
    testing/initial_shapes.h
    testing/small_spectra.h
    testing/network_collections.h
    testing/joint_instances.h
    testing/command_runner.h
    testing/fifo.h
    testing/sanitizers.h
    testing/nearest_rows_reference.h
  SRCS mesh_files.cc command_runner.cc fifo.cc
  DEPS cmaps::mesh cmaps::shape Eigen3::Eigen absl::status absl::statusor absl::strings
       GTest::gmock GTest::gtest)

# The largest single allocation of a piece of code (largest_allocation.h): it replaces
# the global operator new, so only the tests that ask for it link it.
cmaps_cc_library(
  NAME largest_allocation
  INCLUDE_DIR ${PROJECT_SOURCE_DIR}/tests
  HDRS testing/largest_allocation.h
  SRCS largest_allocation.cc)
