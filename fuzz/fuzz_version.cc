#include "fuzz_version.h"

#include <memory>
#include <sstream>

#include "cmaps/base/progress.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "fuzz_shapes.h"

namespace cmaps::fuzz {
namespace {

absl::StatusOr<std::shared_ptr<const server::LoadedVersion>> Build() {
  BuiltCollection collection;
  collection.shapes = FuzzShapes();
  collection.sigma = CollectionSigma(collection.shapes);
  std::istringstream csv(FuzzInitialMapsCsv(/*with_weight=*/true));
  absl::StatusOr<ModelGraph> initial = ParseModelGraphCsv(csv, "fuzz", FuzzShapes());
  if (!initial.ok()) return initial.status();
  collection.initial = *initial;
  NullProgress progress;
  BuildSummary summary;
  if (absl::Status built = BuildMaps(collection, *std::move(initial),
                                     ConsistentMapsOptions{}, progress, &summary);
      !built.ok()) {
    return built;
  }
  return server::LoadedVersion::FromBuilt("fuzz", 1, std::move(collection), 0);
}

}  // namespace

absl::StatusOr<const server::LoadedVersion*> FuzzVersion() {
  static const auto* version =
      new absl::StatusOr<std::shared_ptr<const server::LoadedVersion>>(Build());
  if (!version->ok()) return version->status();
  return version->value().get();
}

}  // namespace cmaps::fuzz
