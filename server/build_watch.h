// WatchBuild: streams a job's BuildEvents. The job tells the watcher when it changes
// (JobObserver); the watcher writes the newest state when no write is in flight, so a
// slow reader sees fewer, newer events instead of a growing queue.
#ifndef CMAPS_SERVER_BUILD_WATCH_H_
#define CMAPS_SERVER_BUILD_WATCH_H_

#include <memory>
#include <mutex>

#include "build_job.h"
#include "cmaps/v1/collections.grpc.pb.h"

namespace cmaps::server {

class BuildWatch final : public grpc::ServerWriteReactor<v1::BuildEvent> {
 public:
  explicit BuildWatch(std::shared_ptr<BuildJob> job);

 private:
  // What the job holds a weak reference to: it outlives the reactor's deletion safely
  // and forwards changes while the reactor is alive.
  struct Link final : JobObserver {
    std::mutex mutex;
    BuildWatch* watch = nullptr;  // null once the RPC is done
    void OnJobChanged() override;
  };

  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;
  // link_->mutex held: writes the job's state if it changed since the last write.
  void MaybeWrite();

  const std::shared_ptr<BuildJob> job_;
  const std::shared_ptr<Link> link_;
  v1::BuildEvent event_;
  uint64_t sent_sequence_ = 0;
  size_t sent_notes_ = 0;
  bool writing_ = false;
  bool sent_any_ = false;
  bool final_sent_ = false;
  bool finished_ = false;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_BUILD_WATCH_H_
