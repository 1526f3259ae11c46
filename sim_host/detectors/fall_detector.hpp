// A fall: the base frame origin below a height (the data sheet's emergency-stop rule, 0.25 m for Pat). Latches
// the first time it happens.
#pragma once

#include <limits>

namespace rmpwbc::sim {

struct FallDetectorSettings {
  double min_base_height = 0.25;  // m
};

class FallDetector {
 public:
  explicit FallDetector(const FallDetectorSettings& settings = {}) : settings_(settings) {}

  void reset() {
    fallen_ = false;
    fall_time_ = -1.0;
    min_height_ = std::numeric_limits<double>::infinity();
  }
  // Returns true once the robot has fallen (latched).
  bool update(double time, double base_height) {
    if (base_height < min_height_) min_height_ = base_height;
    if (!fallen_ && base_height < settings_.min_base_height) {
      fallen_ = true;
      fall_time_ = time;
    }
    return fallen_;
  }
  [[nodiscard]] bool fallen() const { return fallen_; }
  [[nodiscard]] double fallTime() const { return fall_time_; }    // s; negative if it has not fallen
  [[nodiscard]] double minimumHeight() const { return min_height_; }
  [[nodiscard]] const FallDetectorSettings& settings() const { return settings_; }

 private:
  FallDetectorSettings settings_;
  bool fallen_ = false;
  double fall_time_ = -1.0;
  double min_height_ = std::numeric_limits<double>::infinity();
};

}  // namespace rmpwbc::sim
