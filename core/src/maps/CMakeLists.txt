# cmaps::maps: point and soft maps, the model graph M_init, vertex-level initial maps
# and their CSV format, and synthetic (corrupted ground-truth) initial maps.
cmaps_cc_library(NAME maps
  SRCS point_map.cc
       model_graph.cc
       vertex_map.cc
       initial_map_csv.cc
       pair_selection.cc
       corruption.cc
       synthetic_initial_maps.cc
       internal/sample_votes.cc
  DEPS cmaps::base cmaps::shape cmaps::eval cmaps::mesh Eigen3::Eigen absl::status absl::statusor
       absl::strings absl::str_format absl::flat_hash_map)
