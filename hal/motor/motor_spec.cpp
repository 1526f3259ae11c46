#include "hal/motor/motor_spec.hpp"

#include <array>

namespace rmpwbc::hal::motor {
namespace {

// Order follows MotorType. Facts from the robots' data sheet (docs/robots.md):
//  - AK80-9: +-12.5 rad, +-25.64 rad/s (V2 firmware), +-18 N m, kp 0..500, kd 0..5; Kt 0.091, R 0.173, peak 2.0
//  - AK60-6: +-12.5 rad, +-50 rad/s, +-15 N m, kp 0..500, kd 0..5; Kt 0.068, R 0.262, peak 1.5
//  - Mini Cheetah: Kt 0.05, R 0.173, peak 3 N m, gear 6. Its controller's protocol ranges (+-12.5 rad,
//    +-65 rad/s, +-18 N m, kp 0..500, kd 0..5) are the constants of the public Mini Cheetah motor firmware.
//  - older firmware variants named by the data sheet: AK80-9 V1.1 +-22.5 rad/s, AK60-6 +-45 rad/s.
// The host must use the variant the motor's firmware uses, or every velocity is scaled wrongly.
constexpr std::array<MotorSpec, kMotorTypeCount> kSpecs{{
    {"AK80-9", {-12.5, 12.5, -25.64, 25.64, 0.0, 500.0, 0.0, 5.0, -18.0, 18.0}, 9.0, 0.091, 0.173, 2.0},
    {"AK60-6", {-12.5, 12.5, -50.0, 50.0, 0.0, 500.0, 0.0, 5.0, -15.0, 15.0}, 6.0, 0.068, 0.262, 1.5},
    {"MiniCheetah", {-12.5, 12.5, -65.0, 65.0, 0.0, 500.0, 0.0, 5.0, -18.0, 18.0}, 6.0, 0.05, 0.173, 3.0},
    {"AK80-9 (V1.1)", {-12.5, 12.5, -22.5, 22.5, 0.0, 500.0, 0.0, 5.0, -18.0, 18.0}, 9.0, 0.091, 0.173, 2.0},
    {"AK60-6 (45 rad/s)", {-12.5, 12.5, -45.0, 45.0, 0.0, 500.0, 0.0, 5.0, -15.0, 15.0}, 6.0, 0.068, 0.262, 1.5},
}};

}  // namespace

const MotorSpec& motorSpec(MotorType type) {
  const auto index = static_cast<std::size_t>(type);
  return kSpecs[index < kSpecs.size() ? index : 0];
}

const char* toString(MotorType type) { return motorSpec(type).name; }

}  // namespace rmpwbc::hal::motor
