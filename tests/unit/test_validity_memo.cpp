// The planner's validity memo answers only what it was told, for the very state it was told.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "validity_memo.hpp"

using porthos::planning::ValidityMemo;

namespace {

// Some answer that depends on every value.
bool answer_for(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v;
  return std::sin(1e3 * sum) > 0.0;
}

}  // namespace

TEST(ValidityMemo, AnswersWhatItWasToldOrNothing) {
  const std::size_t dimension = 7;
  ValidityMemo memo(dimension, 64);  // few slots: many states share one
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(-2.0, 2.0);
  std::vector<std::vector<double>> told;
  for (int i = 0; i < 500; ++i) {
    std::vector<double> x(dimension);
    for (double& v : x) v = value(rng);
    memo.store(x.data(), answer_for(x));
    told.push_back(x);
  }
  // The last state stored is always found.
  ASSERT_EQ(memo.find(told.back().data()), answer_for(told.back()));
  int found = 0;
  for (const auto& x : told) {
    const auto known = memo.find(x.data());
    if (!known) continue;
    ++found;
    EXPECT_EQ(*known, answer_for(x));
  }
  EXPECT_GT(found, 40);  // the slots still hold most of the last ones
  // A state one bit away from a stored one, in its last value, is another state.
  std::vector<double> near = told.back();
  near.back() = std::nextafter(near.back(), 10.0);
  EXPECT_FALSE(memo.find(near.data()).has_value());
  // Never told: nothing, not even for the all-zero state its empty slots' keys look like.
  ValidityMemo empty(dimension, 64);
  EXPECT_FALSE(empty.find(told.front().data()).has_value());
  EXPECT_FALSE(empty.find(std::vector<double>(dimension, 0.0).data()).has_value());
}
