#pragma once
// OMPL's Dubins state space with its own curve computation. OMPL 1.5.2 (as Debian builds it, with
// assertions) aborts the process in dubinsLSL/RSR when a heading lies within ~5e-7 rad of the
// line to the next state: it rounds such angles to 0 and then asserts that the segments reach the
// goal. This subclass computes every word itself, keeps the words whose segments really reach
// the goal, and hands OMPL's own interpolation the result, so no OMPL assertion is reachable.

#include <ompl/base/spaces/DubinsStateSpace.h>

namespace porthos::planning {

class SafeDubinsStateSpace : public ompl::base::DubinsStateSpace {
 public:
  explicit SafeDubinsStateSpace(double turning_radius)
      : ompl::base::DubinsStateSpace(turning_radius, false) {}

  // The shortest forward Dubins curve from `from` to `to` (lengths in turning radii).
  DubinsPath curve(const ompl::base::State* from, const ompl::base::State* to) const;

  double distance(const ompl::base::State* a, const ompl::base::State* b) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   bool& first_time, DubinsPath& path, ompl::base::State* state) const override;
};

// The shortest Dubins word for a unit turning radius, from (0, 0, alpha) to (d, 0, beta):
// index into DubinsStateSpace::dubinsPathType (LSL, RSR, RSL, LSR, RLR, LRL) and the three
// segment lengths, or index -1 when none reaches (only for d = 0 and alpha != beta, never).
struct DubinsWord {
  int type = -1;
  double lengths[3] = {0, 0, 0};
  double length() const { return lengths[0] + lengths[1] + lengths[2]; }
};
DubinsWord shortest_dubins_word(double d, double alpha, double beta);

}  // namespace porthos::planning
