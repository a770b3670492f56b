# Benchmarks: Google Benchmark kernels and end-to-end drivers that print figures. The
# drivers read their flags with the CLI's parser (cmaps::command_line, bench_flags.h).

# Experiment tool: initial maps from ground truth with seeded corruption, as CSV.
cmaps_cc_bench(NAME cmaps-make-initial-maps SRCS make_initial_maps.cc
  DEPS cmaps::maps cmaps::command_line)
cmaps_cc_bench(NAME sharpening_bench SRCS sharpening_bench.cc DEPS cmaps::sync cmaps::shape cmaps::mesh benchmark::benchmark)
# Shape preprocessing (geodesic FPS + 512 x 512 matrix) on a 5k-vertex shape, 1 and 2
# threads; also one fast-marching solve and the sequential sampling alone.
cmaps_cc_bench(NAME preprocess_bench SRCS preprocess_bench.cc
  DEPS cmaps::shape cmaps::mesh benchmark::benchmark OpenMP::OpenMP_CXX)
target_include_directories(preprocess_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
cmaps_cc_bench(NAME joint_optimization_bench SRCS joint_optimization_bench.cc DEPS cmaps::sync benchmark::benchmark)
# Soft maps by diffusion (Sec. 3) on faust5k with corrupted ground-truth initial maps:
# argmax error, entries per row and time for the three strategies of Fig. 5.
cmaps_cc_bench(NAME diffusion_bench SRCS diffusion_bench.cc
  DEPS cmaps::sync cmaps::maps cmaps::eval cmaps::shape cmaps::mesh cmaps::command_line
       OpenMP::OpenMP_CXX)
# Initial maps from meshes alone on faust5k / tosca5k subsets (a driver printing figures).
cmaps_cc_bench(NAME initial_maps_bench SRCS initial_maps_bench.cc
  DEPS cmaps::initial cmaps::eval cmaps::shape cmaps::mesh)
# One built-in initial map, part by part (fit, whole match), CPU per pair on 1 thread;
# optionally against the double-precision reference chain.
cmaps_cc_bench(NAME matcher_bench SRCS matcher_bench.cc
  DEPS cmaps::initial cmaps::collection cmaps::shape cmaps::mesh cmaps::command_line)
# Point lookups, whole maps, network + index build time and memory on synthetic networks.
cmaps_cc_bench(NAME network_bench SRCS network_bench.cc DEPS cmaps::network benchmark::benchmark)
# The network stage alone at any n (a driver printing figures and checksums of the result).
cmaps_cc_bench(NAME network_scale SRCS network_scale.cc DEPS cmaps::network cmaps::command_line)
# Both build their shapes with tests/testing's ShapeFromPoints (header-only).
target_include_directories(network_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(network_scale PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# The whole build pipeline on a benchmark collection (FAUST-20 by default, from
# corrupted ground-truth maps or the built-in matcher): stage times, memory, accuracy.
cmaps_cc_bench(NAME collection_bench SRCS collection_bench.cc
  DEPS cmaps::pipeline cmaps::maps cmaps::eval cmaps::command_line)
# The accuracy of a built snapshot against its collection's ground truth, over the
# maps into a sample of target shapes (large collections).
cmaps_cc_bench(NAME snapshot_accuracy SRCS snapshot_accuracy.cc
  DEPS cmaps::pipeline cmaps::eval cmaps::store cmaps::command_line)
# The service on the default collection, server in-process on loopback: build over RPC,
# dense GetMap latency (first and cached), sample-map throughput, RSS.
cmaps_cc_bench(NAME service_bench SRCS service_bench.cc DEPS cmaps::server cmaps::collection
  cmaps::command_line)
# Dense vertex maps from the snapshot's per-shape data: first request of a loaded
# snapshot, per-pair time at 5k vertices (1 and 2 threads), optionally the method before.
cmaps_cc_bench(NAME dense_maps_bench SRCS dense_maps_bench.cc
  DEPS cmaps::pipeline cmaps::collection cmaps::command_line)
# Point lookups of one snapshot three ways in one run: a dense table of the answers (the
# floor), the query index in-process, and unary gRPC on loopback (1 and 256 points).
cmaps_cc_bench(NAME lookup_floor_bench SRCS lookup_floor_bench.cc
  DEPS cmaps::server cmaps::pipeline cmaps::command_line)

# Issue 13: sparse keypoint initial maps from ground truth, and two classic
# permutation-synchronisation methods as references (bench only, not the product).
cmaps_cc_library(NAME bench_sparse
  PCH eigen
  INCLUDE_DIR ${PROJECT_SOURCE_DIR}/bench
  HDRS sparse/keypoint_maps.h sparse/permutation_sync.h
  SRCS sparse/keypoint_maps.cc sparse/permutation_sync.cc
  DEPS cmaps::eval cmaps::maps cmaps::shape OpenMP::OpenMP_CXX)
# Writes the keypoint maps as the initial-maps CSV that `cmaps build --initial-maps`
# reads.
cmaps_cc_bench(NAME cmaps-make-sparse-maps SRCS make_sparse_maps.cc
  DEPS cmaps::bench_sparse cmaps::maps cmaps::mesh cmaps::command_line)
# The issue's table: input, the two references and cmaps on FAUST-20 and TOSCA classes.
cmaps_cc_bench(NAME sparse_maps_bench SRCS sparse_maps_bench.cc
  DEPS cmaps::bench_sparse cmaps::pipeline cmaps::command_line OpenMP::OpenMP_CXX)
if(CMAPS_BUILD_TESTS)
  cmaps_cc_test(NAME bench_sparse_test SRCS ${PROJECT_SOURCE_DIR}/tests/bench/sparse_test.cc
    DEPS cmaps::bench_sparse)
endif()
# Issue 16: one SHREC'07 class (different bodies), randomly moved, from meshes alone:
# initial / consistent feature-point errors (plain and flip-tolerant), Table 1 stats.
cmaps_cc_bench(NAME shrec_bench SRCS shrec_bench.cc
  DEPS cmaps::pipeline cmaps::eval cmaps::mesh cmaps::command_line)
