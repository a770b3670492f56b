#include "collection_registry.h"

#include "absl/strings/str_cat.h"
#include "collection_store.h"

namespace cmaps::server {

absl::StatusOr<VersionPtr> CollectionRegistry::Resolve(
    const v1::CollectionRef& ref) const {
  if (absl::Status status = CheckCollectionName(ref.collection(), "ref.collection");
      !status.ok()) {
    return status;
  }
  if (!ready_) {
    return absl::UnavailableError("the server is still loading its collections; retry");
  }
  const std::shared_ptr<const State> state = state_.load();
  const auto found = state->find(ref.collection());
  if (found == state->end() || found->second.empty()) {
    return absl::NotFoundError(
        absl::StrCat("ref.collection: no collection '", ref.collection(), "'"));
  }
  const Versions& versions = found->second;
  if (ref.version() == 0) return versions.rbegin()->second;
  const auto version = versions.find(ref.version());
  if (version == versions.end()) {
    return absl::FailedPreconditionError(
        absl::StrCat("ref.version: version ", ref.version(), " of '", ref.collection(),
                     "' is gone (current: ", versions.rbegin()->first, ")"));
  }
  return version->second;
}

std::vector<uint64_t> CollectionRegistry::Publish(VersionPtr version, int keep) {
  std::lock_guard lock(writer_);
  auto next = std::make_shared<State>(*state_.load());
  Versions& versions = (*next)[version->name()];
  versions[version->version()] = std::move(version);
  std::vector<uint64_t> dropped;
  while (static_cast<int>(versions.size()) > keep) {
    dropped.push_back(versions.begin()->first);
    versions.erase(versions.begin());
  }
  state_.store(std::move(next));
  return dropped;
}

std::vector<uint64_t> CollectionRegistry::Remove(const std::string& name,
                                                 uint64_t version) {
  std::lock_guard lock(writer_);
  auto next = std::make_shared<State>(*state_.load());
  const auto found = next->find(name);
  if (found == next->end()) return {};
  std::vector<uint64_t> removed;
  if (version == 0) {
    for (const auto& [number, loaded] : found->second) removed.push_back(number);
    next->erase(found);
  } else if (found->second.erase(version) > 0) {
    removed.push_back(version);
    if (found->second.empty()) next->erase(found);
  }
  state_.store(std::move(next));
  return removed;
}

}  // namespace cmaps::server
