#pragma once
// GET /v1/state's document, serialised once per published snapshot however many clients poll:
// sixteen pollers of a 500 Hz simulation share one serialisation per step instead of making one
// each. Any HTTP thread may call it.

#include <memory>
#include <mutex>
#include <string>

#include "sim/snapshot.hpp"

namespace porthos::routes {

class StateDocumentCache {
 public:
  // The state document (JSON text) of `snapshot`, made by the first caller that asks for it.
  std::shared_ptr<const std::string> document(const sim::SnapshotPtr& snapshot);

 private:
  std::mutex mutex_;
  sim::SnapshotPtr snapshot_;  // what `document_` was made from (held: its address stays unique)
  std::shared_ptr<const std::string> document_;
};

}  // namespace porthos::routes
