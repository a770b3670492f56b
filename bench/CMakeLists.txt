# Benchmarks: Google Benchmark kernels and end-to-end drivers that print figures.
