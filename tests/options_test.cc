// Every Options struct of core: its defaults validate, and it is listed here (the test
// reads the public headers, so a new Options struct without a defaults test fails).
// The structs without a Validate() test of their own also get one failing case per
// rule, nested options included.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cmaps/collection/default_collection.h"
#include "cmaps/eval/curve_plot.h"
#include "cmaps/initial/dense_map.h"
#include "cmaps/initial/descriptors.h"
#include "cmaps/initial/extremities.h"
#include "cmaps/initial/extremity_matcher.h"
#include "cmaps/initial/functional_map.h"
#include "cmaps/initial/initial_maps.h"
#include "cmaps/initial/laplacian.h"
#include "cmaps/initial/pairwise_matcher.h"
#include "cmaps/initial/shape_spectrum.h"
#include "cmaps/initial/spectral_basis.h"
#include "cmaps/maps/corruption.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/maps/pair_selection.h"
#include "cmaps/maps/synthetic_initial_maps.h"
#include "cmaps/mesh/mesh_io.h"
#include "cmaps/network/network.h"
#include "cmaps/network/quality.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/collection_evaluation.h"
#include "cmaps/pipeline/consistent_maps.h"
#include "cmaps/pipeline/dense_maps.h"
#include "cmaps/pipeline/guided_initial_maps.h"
#include "cmaps/shape/farthest_point_sampling.h"
#include "cmaps/shape/geodesic_distance.h"
#include "cmaps/shape/shape.h"
#include "cmaps/sync/cycle_pruning.h"
#include "cmaps/sync/diffusion.h"
#include "cmaps/sync/joint_optimization.h"
#include "cmaps/sync/sharpening.h"
#include "cmaps/sync/sparse_initial_maps.h"

namespace cmaps {
namespace {

namespace fs = std::filesystem;

struct Defaults {
  std::string name;
  absl::Status status;  // of T{}.Validate()
};

#define CMAPS_DEFAULTS(T) \
  Defaults { #T, T{}.Validate() }

std::vector<Defaults> AllDefaults() {
  return {
      CMAPS_DEFAULTS(AnchorExtensionOptions),
      CMAPS_DEFAULTS(BuildOptions),
      CMAPS_DEFAULTS(CollectionEvaluationOptions),
      CMAPS_DEFAULTS(ConsistentMapsOptions),
      CMAPS_DEFAULTS(CorruptionOptions),
      CMAPS_DEFAULTS(CurvePlotOptions),
      CMAPS_DEFAULTS(CyclePruningOptions),
      CMAPS_DEFAULTS(DefaultCollectionOptions),
      CMAPS_DEFAULTS(DenseMapOptions),
      CMAPS_DEFAULTS(DenseMapsOptions),
      CMAPS_DEFAULTS(DiffusionOptions),
      CMAPS_DEFAULTS(EigenOptions),
      CMAPS_DEFAULTS(ExtremityMatcherOptions),
      CMAPS_DEFAULTS(ExtremityOptions),
      CMAPS_DEFAULTS(FarthestPointSamplingOptions),
      CMAPS_DEFAULTS(FunctionalMapOptions),
      CMAPS_DEFAULTS(GeodesicOptions),
      CMAPS_DEFAULTS(GuidedInitialMapsOptions),
      CMAPS_DEFAULTS(InitialMapCsvOptions),
      CMAPS_DEFAULTS(InitialMapOptions),
      CMAPS_DEFAULTS(JointOptimizationOptions),
      CMAPS_DEFAULTS(LaplacianOptions),
      CMAPS_DEFAULTS(MatcherOptions),
      CMAPS_DEFAULTS(MeshLoadOptions),
      CMAPS_DEFAULTS(NetworkOptions),
      CMAPS_DEFAULTS(PairSelectionOptions),
      CMAPS_DEFAULTS(PermutationSyncOptions),
      CMAPS_DEFAULTS(PreprocessOptions),
      CMAPS_DEFAULTS(QualityOptions),
      CMAPS_DEFAULTS(SharpeningOptions),
      CMAPS_DEFAULTS(SparseMapsOptions),
      CMAPS_DEFAULTS(SpectrumOptions),
      CMAPS_DEFAULTS(SyntheticMapsOptions),
      CMAPS_DEFAULTS(WksOptions),
      CMAPS_DEFAULTS(ZoomOutOptions),
  };
}

TEST(OptionsTest, EveryDefaultValidates) {
  for (const Defaults& defaults : AllDefaults()) {
    EXPECT_TRUE(defaults.status.ok()) << defaults.name << ": " << defaults.status;
  }
}

TEST(OptionsTest, EveryOptionsStructOfThePublicHeadersIsListed) {
  std::set<std::string> listed;
  for (const Defaults& defaults : AllDefaults()) listed.insert(defaults.name);
  const std::regex declaration(R"(^struct (\w+Options) \{)");
  std::set<std::string> declared;
  for (const auto& entry :
       fs::recursive_directory_iterator(fs::path(CMAPS_SOURCE_DIR) / "core/include")) {
    if (entry.path().extension() != ".h") continue;
    std::ifstream in(entry.path());
    std::string line;
    std::smatch match;
    while (std::getline(in, line)) {
      if (std::regex_search(line, match, declaration)) declared.insert(match[1]);
    }
  }
  EXPECT_GE(declared.size(), 28);
  for (const std::string& name : declared) {
    EXPECT_TRUE(listed.count(name) > 0) << name << " has no defaults test";
  }
}

TEST(OptionsTest, BuildOptionsCheckTheirPartsAndTheShapeCount) {
  BuildOptions options;
  options.min_shapes = 0;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.preprocess.num_samples = 1;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.load.max_file_bytes = 0;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.maps.max_bases = 0;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.initial.matcher.functional_map.basis_size = 1;
  EXPECT_FALSE(options.Validate().ok());
}

TEST(OptionsTest, ConsistentMapsOptionsCheckTheirParts) {
  ConsistentMapsOptions options;
  options.max_bases = 0;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.stop_relative_change = -0.1;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.diffusion.max_steps = 0;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.quality.neighbors = 0;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.sparse.sparse_coverage = 0.0;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.sparse.sync.min_cosine = 2.0;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.sparse.extension.anchors = 0;
  EXPECT_FALSE(options.Validate().ok());
}

TEST(OptionsTest, QualityOptions) {
  QualityOptions options;
  options.neighbors = 0;
  EXPECT_FALSE(options.Validate().ok());
  options = {};
  options.max_sampled_cycles = 0;
  EXPECT_FALSE(options.Validate().ok());
}

TEST(OptionsTest, DenseOptionsCheckSizesThreadsAndZoomOut) {
  DenseMapsOptions dense_maps;
  dense_maps.num_threads = 0;
  EXPECT_FALSE(dense_maps.Validate().ok());
  dense_maps = {};
  dense_maps.dense.initial_size = 1;
  EXPECT_FALSE(dense_maps.Validate().ok());
  DenseMapOptions dense;
  dense.zoomout.step = 0;
  EXPECT_FALSE(dense.Validate().ok());
  // The evaluation checks its dense options only when it makes maps dense.
  CollectionEvaluationOptions evaluation;
  evaluation.dense.num_threads = 0;
  EXPECT_TRUE(evaluation.Validate().ok());
  evaluation.dense_vertex_maps = true;
  EXPECT_FALSE(evaluation.Validate().ok());
}

TEST(OptionsTest, SpectralOptions) {
  FunctionalMapOptions functional;
  functional.basis_size = 1;
  EXPECT_FALSE(functional.Validate().ok());
  functional = {};
  functional.laplacian_weight = -1.0;
  EXPECT_FALSE(functional.Validate().ok());
  functional = {};
  functional.descriptor_weight = 0.0;
  EXPECT_FALSE(functional.Validate().ok());
  ZoomOutOptions zoomout;
  zoomout.final_size = 1;
  EXPECT_FALSE(zoomout.Validate().ok());
  WksOptions wks;
  wks.num_energies = 0;
  EXPECT_FALSE(wks.Validate().ok());
  wks = {};
  wks.variance = 0.0;
  EXPECT_FALSE(wks.Validate().ok());
}

TEST(OptionsTest, SyntheticMapsOptionsCheckTheCorruption) {
  SyntheticMapsOptions options;
  options.corruption.wrong_fraction = 1.5;
  EXPECT_FALSE(options.Validate().ok());
}

}  // namespace
}  // namespace cmaps
