#pragma once
// A plan request refused before any planning time is spent (bad planner, limits, collisions,
// unreachable goals), arm or base.

#include "porthos/common/error.hpp"

namespace porthos::planning {

class PlanRequestError : public Error {
 public:
  using Error::Error;
};

}  // namespace porthos::planning
