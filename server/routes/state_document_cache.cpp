#include "routes/state_document_cache.hpp"

#include "routes/json_views.hpp"

namespace porthos::routes {

std::shared_ptr<const std::string> StateDocumentCache::document(const sim::SnapshotPtr& snapshot) {
  {
    std::lock_guard lock(mutex_);
    if (snapshot_ == snapshot) return document_;
  }
  // Made outside the lock: two threads racing for a new snapshot both serialise it, once.
  auto made = std::make_shared<const std::string>(
      state_json(*snapshot, *snapshot->scene)
          .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  std::lock_guard lock(mutex_);
  snapshot_ = snapshot;
  document_ = made;
  return made;
}

}  // namespace porthos::routes
