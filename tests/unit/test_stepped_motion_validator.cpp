// SteppedMotionValidator against OMPL's DiscreteMotionValidator at the same step: the same
// answers from the same states asked in the same order.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "stepped_motion_validator.hpp"

namespace ob = ompl::base;
using porthos::planning::SteppedMotionValidator;

namespace {

struct Asked {
  std::vector<std::vector<double>> states;
};

// A 3-D box with a ball in the middle; every question is recorded.
ob::SpaceInformationPtr ball_world(Asked& asked) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  space->setBounds(-1.0, 1.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&asked](const ob::State* state) {
    const double* x = state->as<ob::RealVectorStateSpace::StateType>()->values;
    asked.states.emplace_back(x, x + 3);
    return x[0] * x[0] + x[1] * x[1] + x[2] * x[2] > 0.5 * 0.5;
  });
  return si;
}

}  // namespace

TEST(SteppedMotionValidator, AsksWhatOmplsDiscreteValidatorAsksAtTheSameStep) {
  for (const double fraction : {0.01, 0.02, 0.3}) {
    Asked by_ompl;
    Asked by_ours;
    const auto ompl_si = ball_world(by_ompl);
    const auto our_si = ball_world(by_ours);
    ompl_si->setStateValidityCheckingResolution(fraction);
    ompl_si->setup();
    our_si->setStateValidityCheckingResolution(0.5);  // unused by ours: it keeps its own step
    our_si->setup();
    const ob::DiscreteMotionValidator ompl_validator(ompl_si);
    const SteppedMotionValidator ours(our_si, fraction * our_si->getMaximumExtent());
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
    ob::ScopedState<> a(ompl_si->getStateSpace());
    ob::ScopedState<> b(ompl_si->getStateSpace());
    ob::ScopedState<> last_ompl(ompl_si->getStateSpace());
    ob::ScopedState<> last_ours(ompl_si->getStateSpace());
    int blocked = 0;
    for (int trial = 0; trial < 200; ++trial) {
      for (int k = 0; k < 3; ++k) {
        a[k] = coordinate(rng);
        b[k] = trial % 10 == 0 ? a[k] : coordinate(rng);  // some motions go nowhere
      }
      const bool clear = ompl_validator.checkMotion(a.get(), b.get());
      EXPECT_EQ(ours.checkMotion(a.get(), b.get()), clear);
      blocked += clear ? 0 : 1;
      std::pair<ob::State*, double> ompl_last{last_ompl.get(), 0.0};
      std::pair<ob::State*, double> our_last{last_ours.get(), 0.0};
      const bool walked_clear = ompl_validator.checkMotion(a.get(), b.get(), ompl_last);
      EXPECT_EQ(ours.checkMotion(a.get(), b.get(), our_last), walked_clear);
      if (walked_clear) continue;  // the last clear state is set only for a blocked motion
      // A motion that goes nowhere: OMPL's fraction is -1/0; ours is the start, 0.
      if (trial % 10 == 0) {
        EXPECT_EQ(our_last.second, 0.0);
        continue;
      }
      EXPECT_DOUBLE_EQ(our_last.second, ompl_last.second);
      for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(last_ours[k], last_ompl[k]);
    }
    EXPECT_GT(blocked, 20) << "the ball must block some motions";
    EXPECT_EQ(by_ours.states, by_ompl.states) << "fraction " << fraction;
    EXPECT_EQ(ours.getValidMotionCount(), ompl_validator.getValidMotionCount());
    EXPECT_EQ(ours.getInvalidMotionCount(), ompl_validator.getInvalidMotionCount());
  }
}
