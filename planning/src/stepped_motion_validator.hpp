#pragma once
// OMPL's discrete motion check (the end state first, then the interior states by halving, as
// DiscreteMotionValidator does) at a step length of its own. The simplifier checks twice as
// coarsely as the planner this way without re-running the state space's setup(), which
// re-estimates its projection's cells on every call: a quarter of a million instructions, twice
// a plan, about 4% of its planning and simplification (issue 18).

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>

namespace porthos::planning {

class SteppedMotionValidator : public ompl::base::MotionValidator {
 public:
  // step: the longest motion between two checked states, in the space's distance.
  SteppedMotionValidator(const ompl::base::SpaceInformationPtr& si, double step)
      : MotionValidator(si), step_(step) {}

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override {
    const bool clear = si_->isValid(s2) && interior_clear(s1, s2);
    count(clear);
    return clear;
  }

  // Walks from s1 and reports the last clear fraction of the motion (and state, when asked).
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override {
    const unsigned n = segments(s1, s2);
    const auto space = si_->getStateSpace();
    ompl::base::State* test = si_->allocState();
    unsigned j = 1;
    for (; j < n; ++j) {
      space->interpolate(s1, s2, static_cast<double>(j) / n, test);
      if (!si_->isValid(test)) break;
    }
    si_->freeState(test);
    const bool clear = j >= n && si_->isValid(s2);  // n is 0 when s1 is s2
    if (!clear) {
      last_valid.second = n > 0 ? static_cast<double>(std::min(j, n) - 1) / n : 0.0;
      if (last_valid.first != nullptr)
        space->interpolate(s1, s2, last_valid.second, last_valid.first);
    }
    count(clear);
    return clear;
  }

 private:
  unsigned segments(const ompl::base::State* s1, const ompl::base::State* s2) const {
    return static_cast<unsigned>(std::ceil(si_->distance(s1, s2) / step_));
  }

  // The states strictly between s1 and s2, middle first.
  bool interior_clear(const ompl::base::State* s1, const ompl::base::State* s2) const {
    const int n = static_cast<int>(segments(s1, s2));
    if (n < 2) return true;
    const auto space = si_->getStateSpace();
    ompl::base::State* test = si_->allocState();
    std::queue<std::pair<int, int>> ranges;
    ranges.emplace(1, n - 1);
    bool clear = true;
    while (clear && !ranges.empty()) {
      const auto [first, last] = ranges.front();
      ranges.pop();
      const int mid = (first + last) / 2;
      space->interpolate(s1, s2, static_cast<double>(mid) / n, test);
      clear = si_->isValid(test);
      if (first < mid) ranges.emplace(first, mid - 1);
      if (last > mid) ranges.emplace(mid + 1, last);
    }
    si_->freeState(test);
    return clear;
  }

  void count(bool clear) const {
    if (clear) {
      ++valid_;
    } else {
      ++invalid_;
    }
  }

  double step_;
};

}  // namespace porthos::planning
