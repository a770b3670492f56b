#include "cmaps/pipeline/snapshot_conversion.h"

#include <string>
#include <utility>

#include "cmaps/base/status_macros.h"
#include "cmaps/network/network_codec.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/dense_data_codec.h"
#include "cmaps/store/model_graph_codec.h"
#include "cmaps/store/shape_codec.h"

namespace cmaps {
namespace {

// The version of each section's encoding, kept in the snapshot's section table (format
// 2; the sections of format-1 files count as version 1). A reader refuses a section
// newer than it knows. NETW and DENS also carry a version inside their payload, which
// format 1 needed.
constexpr uint32_t kShapesSectionVersion = 1;
constexpr uint32_t kModelGraphSectionVersion = 1;
constexpr uint32_t kNetworkSectionVersion = 1;
constexpr uint32_t kDenseDataSectionVersion = 1;

}  // namespace

SnapshotFile ToSnapshot(const BuiltCollection& collection) {
  SnapshotFile file;
  file.SetSection(kShapesSectionTag, EncodeShapes(collection.shapes),
                  kShapesSectionVersion);
  if (collection.initial) {
    file.SetSection(kModelGraphSectionTag, EncodeModelGraph(*collection.initial),
                    kModelGraphSectionVersion);
  }
  if (collection.maps) {
    file.SetSection(kNetworkSectionTag, EncodeNetwork(collection.maps->network),
                    kNetworkSectionVersion);
  }
  if (collection.dense_data) {
    file.SetSection(kDenseDataSectionTag, EncodeDenseData(*collection.dense_data),
                    kDenseDataSectionVersion);
  }
  return file;
}

absl::StatusOr<BuiltCollection> FromSnapshot(const SnapshotFile& file) {
  CMAPS_ASSIGN_OR_RETURN(const std::string* shapes,
                         file.SupportedSection(kShapesSectionTag, kShapesSectionVersion));
  if (shapes == nullptr) return absl::DataLossError("snapshot has no shape section");
  BuiltCollection collection;
  CMAPS_ASSIGN_OR_RETURN(collection.shapes, DecodeShapes(*shapes));
  collection.sigma = CollectionSigma(collection.shapes);
  CMAPS_ASSIGN_OR_RETURN(
      const std::string* initial,
      file.SupportedSection(kModelGraphSectionTag, kModelGraphSectionVersion));
  if (initial != nullptr) {
    CMAPS_ASSIGN_OR_RETURN(collection.initial,
                           DecodeModelGraph(*initial, collection.shapes));
  }
  CMAPS_ASSIGN_OR_RETURN(
      const std::string* network,
      file.SupportedSection(kNetworkSectionTag, kNetworkSectionVersion));
  if (network != nullptr) {
    ConsistentMaps maps;
    CMAPS_ASSIGN_OR_RETURN(maps.network, DecodeNetwork(*network, collection.shapes));
    maps.bases = maps.network.base_shapes();
    collection.maps = std::move(maps);
  }
  CMAPS_ASSIGN_OR_RETURN(
      const std::string* dense,
      file.SupportedSection(kDenseDataSectionTag, kDenseDataSectionVersion));
  if (dense != nullptr) {
    CMAPS_ASSIGN_OR_RETURN(collection.dense_data,
                           DecodeDenseData(*dense, collection.shapes));
  }
  return collection;
}

}  // namespace cmaps
