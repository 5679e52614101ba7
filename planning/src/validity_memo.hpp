#pragma once
// A direct-mapped cache of validity answers, keyed by the state bit for bit. OMPL asks about
// the same states again and again: a motion's end is checked with every motion to it (the
// simplifier tries many to each path vertex), and a path's check re-checks the states its
// segments were made from. Its answer is the checker's, so a hit changes nothing but the time.

#include <bit>
#include <cassert>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

namespace porthos::planning {

class ValidityMemo {
 public:
  explicit ValidityMemo(std::size_t dimension, std::size_t slots = 2048)
      : dimension_(dimension), keys_(dimension * slots), answers_(slots, kEmpty) {
    assert(dimension > 0 && slots > 0);
  }

  // The answer stored for x (dimension values), if it is still there.
  std::optional<bool> find(const double* x) const {
    const std::size_t s = slot(x);
    if (answers_[s] == kEmpty || !same(s, x)) return std::nullopt;
    return answers_[s] == kValid;
  }

  // Keeps the answer for x, in place of whatever shared its slot.
  void store(const double* x, bool valid) {
    const std::size_t s = slot(x);
    std::memcpy(&keys_[s * dimension_], x, dimension_ * sizeof(double));
    answers_[s] = valid ? kValid : kInvalid;
  }

 private:
  static constexpr signed char kEmpty = -1;
  static constexpr signed char kInvalid = 0;
  static constexpr signed char kValid = 1;

  std::size_t slot(const double* x) const {
    std::uint64_t hash = 0x9e3779b97f4a7c15ULL;
    for (std::size_t k = 0; k < dimension_; ++k) {
      hash = (hash ^ std::bit_cast<std::uint64_t>(x[k])) * 0xff51afd7ed558ccdULL;
      hash ^= hash >> 32;
    }
    return hash % answers_.size();
  }
  bool same(std::size_t s, const double* x) const {
    return std::memcmp(&keys_[s * dimension_], x, dimension_ * sizeof(double)) == 0;
  }

  std::size_t dimension_;
  std::vector<double> keys_;          // slots x dimension: each slot's state
  std::vector<signed char> answers_;  // per slot: kEmpty, kInvalid or kValid
};

}  // namespace porthos::planning
