# cmaps::maps: point and soft maps, the model graph M_init, vertex-level initial maps
# and their CSV format, and synthetic (corrupted ground-truth) initial maps.
cmaps_cc_library(
  NAME maps
  PCH eigen
  HDRS
    cmaps/maps/corruption.h
    cmaps/maps/initial_map_csv.h
    cmaps/maps/map_cycle_scores.h
    cmaps/maps/model_graph.h
    cmaps/maps/pair_selection.h
    cmaps/maps/point_map.h
    cmaps/maps/synthetic_initial_maps.h
    cmaps/maps/vertex_map.h
  SRCS point_map.cc
       model_graph.cc
       map_cycle_scores.cc
       vertex_map.cc
       initial_map_csv.cc
       pair_selection.cc
       corruption.cc
       synthetic_initial_maps.cc
       internal/sample_votes.cc
  DEPS cmaps::base cmaps::shape cmaps::eval cmaps::mesh Eigen3::Eigen absl::status absl::statusor
       absl::strings absl::str_format absl::flat_hash_map)
