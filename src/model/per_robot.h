#pragma once
/// \file One value per robot, or one value the whole team shares: what a heterogeneous team
/// (README, "Heterogeneous teams") changes in the engines and laws without a branch per robot.

#include <cstddef>
#include <utility>
#include <vector>

namespace tocsim::model {

/// v[i] is robot i's value: its own, or the team's one shared value (stride 0). A team of
/// identical robots keeps one value, so it costs what it did before teams could differ.
template <typename T>
class PerRobot {
 public:
  PerRobot() = default;
  explicit PerRobot(T shared) : values_{std::move(shared)} {}
  explicit PerRobot(std::vector<T> each) : values_(std::move(each)), stride_(1) {}

  const T& operator[](std::size_t i) const { return values_[i * stride_]; }
  /// True when every robot has the one value.
  bool shared() const { return stride_ == 0; }

 private:
  std::vector<T> values_;
  std::size_t stride_ = 0;
};

}  // namespace tocsim::model
