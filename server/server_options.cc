#include "server_options.h"

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps::server {
namespace {

absl::Status Positive(int64_t value, const char* name) {
  if (value > 0) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(name, " must be > 0, got ", value));
}

}  // namespace

absl::Status ServerLimits::Validate() const {
  for (const auto& [value, name] : {
           std::pair<int64_t, const char*>{max_upload_bytes, "max_upload_bytes"},
           {max_shapes, "max_shapes"},
           {max_vertices, "max_vertices"},
           {max_concurrent_builds, "max_concurrent_builds"},
           {max_queued_builds, "max_queued_builds"},
           {max_concurrent_streams, "max_concurrent_streams"},
           {max_message_bytes, "max_message_bytes"},
           {max_lookup_points, "max_lookup_points"},
           {dense_cache_bytes, "dense_cache_bytes"},
       }) {
    CMAPS_RETURN_IF_ERROR(Positive(value, name));
  }
  if (max_stream_message_bytes < 256 ||
      max_stream_message_bytes > kMaxStreamMessageBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_stream_message_bytes must be in [256, ", kMaxStreamMessageBytes,
                     "], got ", max_stream_message_bytes));
  }
  if (max_queued_builds < max_concurrent_builds) {
    return absl::InvalidArgumentError(
        "max_queued_builds must be >= max_concurrent_builds");
  }
  return absl::OkStatus();
}

absl::Status ServerOptions::Validate() const {
  if (listen.empty()) return absl::InvalidArgumentError("--listen is required");
  if (data_dir.empty()) return absl::InvalidArgumentError("--data-dir is required");
  if (tls_cert_file.empty() != tls_key_file.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key go together");
  }
  if (worker_threads < 1 || worker_threads > 256) {
    return absl::InvalidArgumentError("--worker-threads must be in [1, 256]");
  }
  if (keep_versions < 1)
    return absl::InvalidArgumentError("--keep-versions must be >= 1");
  if (!(grace_seconds >= 0.0 && grace_seconds <= 3600.0)) {
    return absl::InvalidArgumentError("--grace-seconds must be in [0, 3600]");
  }
  if (max_connection_age_seconds < 0) {
    return absl::InvalidArgumentError("--max-connection-age-seconds must be >= 0");
  }
  return limits.Validate();
}

}  // namespace cmaps::server
