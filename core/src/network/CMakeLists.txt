# cmaps::network: the hub-and-spoke correspondence network (Sec. 5): eq 14 weights,
# M_seed (MST + greedy), the query index (eq 15), quality (eqs 16-17), snapshot encoding.
cmaps_cc_library(
  NAME network
  PCH eigen
  HDRS
    cmaps/network/cycle_errors.h
    cmaps/network/edge_weights.h
    cmaps/network/network.h
    cmaps/network/network_codec.h
    cmaps/network/quality.h
    cmaps/network/query_index.h
  SRCS
    edge_weights.cc
    query_index.cc
    network.cc
    build_network.cc
    quality.cc
    cycle_errors.cc
    network_codec.cc
    internal/target_column.cc
    internal/base_column.cc
    internal/quality_terms.cc
    internal/seed_search.cc
  DEPS
    cmaps::base
    cmaps::shape
    cmaps::maps
    cmaps::sync
    cmaps::store
    Eigen3::Eigen
    absl::status
    absl::statusor
    absl::strings
    absl::str_format
    absl::flat_hash_set
    OpenMP::OpenMP_CXX
)
