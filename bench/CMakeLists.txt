# Benchmarks: Google Benchmark kernels and end-to-end drivers that print figures.

# Experiment tool: initial maps from ground truth with seeded corruption, as CSV.
cmaps_cc_bench(NAME cmaps-make-initial-maps SRCS make_initial_maps.cc DEPS cmaps::maps)
cmaps_cc_bench(NAME sharpening_bench SRCS sharpening_bench.cc DEPS cmaps::sync benchmark::benchmark)
