// cmaps.v1.Transfer (proto/cmaps/v1/transfer.proto): per-vertex attributes carried
// from a source shape to a target shape through the dense map phi_ji.
#ifndef CMAPS_SERVER_TRANSFER_SERVICE_H_
#define CMAPS_SERVER_TRANSFER_SERVICE_H_

#include "cmaps/v1/transfer.grpc.pb.h"
#include "service_context.h"

namespace cmaps::server {

inline constexpr int kMaxTransferChannels = 64;
inline constexpr int kMaxTransferComponents = 256;
inline constexpr int64_t kMaxTransferValues = int64_t{32} << 20;
inline constexpr int kTransferChunkValues = 100'000;  // 800 kB of doubles per message

class TransferService final : public v1::Transfer::CallbackService {
 public:
  explicit TransferService(const ServiceContext& service) : service_(service) {}

  grpc::ServerBidiReactor<v1::TransferRequest, v1::TransferResult>* TransferAttributes(
      grpc::CallbackServerContext* context) override;

 private:
  const ServiceContext& service_;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_TRANSFER_SERVICE_H_
