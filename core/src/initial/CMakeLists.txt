# cmaps::initial: spectral per-shape data, the pairwise functional-map matcher and the
# construction of the model graph M_init from meshes alone.
cmaps_cc_library(
  NAME initial
  PCH eigen
  HDRS
    cmaps/initial/dense_map.h
    cmaps/initial/dense_shape_data.h
    cmaps/initial/candidate_selection.h
    cmaps/initial/descriptors.h
    cmaps/initial/extremities.h
    cmaps/initial/extremity_matcher.h
    cmaps/initial/functional_map.h
    cmaps/initial/initial_maps.h
    cmaps/initial/laplacian.h
    cmaps/initial/map_orientation.h
    cmaps/initial/pairwise_matcher.h
    cmaps/initial/shape_spectrum.h
    cmaps/initial/spectral_basis.h
  SRCS laplacian.cc spectral_basis.cc descriptors.cc shape_spectrum.cc functional_map.cc
       pairwise_matcher.cc initial_maps.cc dense_map.cc dense_shape_data.cc map_orientation.cc
       extremities.cc extremity_matcher.cc candidate_selection.cc
       internal/nearest_rows.cc internal/pruned_nearest_rows.cc internal/spectral_zoomout.cc
  DEPS cmaps::base cmaps::shape cmaps::maps cmaps::mesh Eigen3::Eigen absl::status absl::statusor
       absl::strings absl::str_format absl::flat_hash_map OpenMP::OpenMP_CXX)
# The nearest-neighbour kernels' multiply-adds may be fused (their AVX2 + FMA clones);
# -std=c++20 otherwise turns contraction off in GCC. Both searches compile their shared
# scores (nearest_rows_kernel.h) with the same flags, so the scores are the same.
set_source_files_properties(internal/nearest_rows.cc internal/pruned_nearest_rows.cc
  PROPERTIES COMPILE_OPTIONS -ffp-contract=fast)
