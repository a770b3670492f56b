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

SnapshotFile ToSnapshot(const BuiltCollection& collection) {
  SnapshotFile file;
  file.SetSection(kShapesSectionTag, EncodeShapes(collection.shapes));
  if (collection.initial) {
    file.SetSection(kModelGraphSectionTag, EncodeModelGraph(*collection.initial));
  }
  if (collection.maps) {
    file.SetSection(kNetworkSectionTag, EncodeNetwork(collection.maps->network));
  }
  if (collection.dense_data) {
    file.SetSection(kDenseDataSectionTag, EncodeDenseData(*collection.dense_data));
  }
  return file;
}

absl::StatusOr<BuiltCollection> FromSnapshot(const SnapshotFile& file) {
  const std::string* shapes = file.FindSection(kShapesSectionTag);
  if (shapes == nullptr) return absl::DataLossError("snapshot has no shape section");
  BuiltCollection collection;
  CMAPS_ASSIGN_OR_RETURN(collection.shapes, DecodeShapes(*shapes));
  collection.sigma = CollectionSigma(collection.shapes);
  if (const std::string* initial = file.FindSection(kModelGraphSectionTag)) {
    CMAPS_ASSIGN_OR_RETURN(collection.initial,
                           DecodeModelGraph(*initial, collection.shapes));
  }
  if (const std::string* network = file.FindSection(kNetworkSectionTag)) {
    ConsistentMaps maps;
    CMAPS_ASSIGN_OR_RETURN(maps.network, DecodeNetwork(*network, collection.shapes));
    maps.bases = maps.network.base_shapes();
    collection.maps = std::move(maps);
  }
  if (const std::string* dense = file.FindSection(kDenseDataSectionTag)) {
    CMAPS_ASSIGN_OR_RETURN(collection.dense_data,
                           DecodeDenseData(*dense, collection.shapes));
  }
  return collection;
}

}  // namespace cmaps
