// The walking command as the controller follows it: the operator's body-frame velocity request (vx forward, vy
// left, yaw rate), from pat-ctl, a gamepad or a scripted course, shaped once per tick into the command the
// reference integrates. PX4-style, in this order, per axis:
//
//   1. a non-finite request (NaN, inf) is rejected: it is treated as stale and counted;
//   2. a stale request (now > valid_until) targets zero: a sender that stops talking stops the robot walking;
//   3. deadband: zero inside +-deadband, outside it the band is subtracted, so the target is continuous in the
//      request (a stick resting near its centre gives exactly zero, and leaving the band does not jump);
//   4. clamp to the limits: forward and backward separately (a biped's feet reach less far behind), sideways and
//      yaw symmetric;
//   5. rate limit: the output moves toward the target by at most max_accel * dt per tick (the linear velocity
//      as a vector, so a diagonal step is not sqrt(2) times faster than a straight one; yaw on its own), so a step
//      of the stick is never a step in the reference.
//
// Deadband before the clamp: the configured maximum stays reachable (a request at or beyond it gives exactly it).
// The class is plain arithmetic on doubles in a fixed order: no allocation, no system call, and the same inputs
// give the same outputs bit for bit (the simulator and the firmware shape identically).
#pragma once

#include <cstdint>

namespace rmpwbc::control {

struct VelocityCommandLimits {
  double max_vx_forward = 0.3;   // m/s, body x forward
  double max_vx_backward = 0.2;  // m/s, body x backward (a magnitude)
  double max_vy = 0.15;          // m/s, body y, either side
  double max_yaw_rate = 0.5;     // rad/s, either sense
  double deadband_linear = 0.02; // m/s, applied to vx and vy separately
  double deadband_yaw = 0.05;    // rad/s
  double max_linear_accel = 0.5; // m/s^2, on the (vx, vy) vector
  double max_yaw_accel = 1.0;    // rad/s^2

  // Why the limits cannot be used (a static sentence), or nullptr. Speeds and deadbands must be finite and >= 0
  // (a zero maximum disables the axis); the accelerations finite and > 0 (with zero the command could never
  // return to zero after a timeout). Upper bounds catch typos: 10 m/s, 10 rad/s, 100 m/s^2, 100 rad/s^2.
  [[nodiscard]] const char* validate() const;
};

// The latest request from the operator's side; handed over whenever a new one arrives.
struct VelocityCommandInput {
  double vx = 0.0;        // m/s, body frame, forward
  double vy = 0.0;        // m/s, body frame, left
  double yaw_rate = 0.0;  // rad/s, counter-clockwise seen from above
  // s, controller clock: after it the request is stale and the target is zero. +infinity: valid until replaced
  // (pat-ctl walk without --for). NaN or -infinity is rejected like a NaN velocity.
  double valid_until = 0.0;
};

struct ShapedVelocityCommand {
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;                      // what the controller follows this tick
  double target_vx = 0.0, target_vy = 0.0, target_yaw_rate = 0.0; // after reject/stale/deadband/clamp
};

// Axis bits of the status masks.
inline constexpr std::uint8_t kAxisVx = 1;
inline constexpr std::uint8_t kAxisVy = 2;
inline constexpr std::uint8_t kAxisYaw = 4;

struct VelocityCommandStatus {
  std::uint8_t clamped_axes = 0;   // this tick: requests beyond a limit (kAxis* bits)
  std::uint8_t deadband_axes = 0;  // this tick: non-zero requests inside the deadband
  bool stale = false;              // this tick: now > valid_until (or the request was rejected)
  bool rejected = false;           // this tick: the request had a NaN/inf field
  bool ramping = false;            // the output has not reached the target yet
  std::uint64_t rejected_inputs = 0;      // ticks whose request was rejected
  std::uint64_t rejected_time_steps = 0;  // ticks with a non-finite or non-positive dt (output held)
  std::uint64_t stale_ticks = 0;          // ticks with a stale (or rejected) request
};

// The target of one request: steps 1-4 above (no state). `status` receives the clamped, deadband, stale and
// rejected flags. pat-firmware uses it to answer `pat-ctl walk` with what the controller will follow.
ShapedVelocityCommand velocityCommandTarget(const VelocityCommandLimits& limits, const VelocityCommandInput& input,
                                            double now, VelocityCommandStatus& status);

class VelocityCommandShaper {
 public:
  using Shaped = ShapedVelocityCommand;

  // Keeps the current limits and returns the reason if `limits` are invalid; nullptr when taken.
  const char* setLimits(const VelocityCommandLimits& limits);
  [[nodiscard]] const VelocityCommandLimits& limits() const { return limits_; }

  // Output zero, status and counters cleared (a new start of the controller).
  void reset();

  // One tick: the latest request, the controller's time `now` (s) and the tick's period `dt` (s).
  const Shaped& update(const VelocityCommandInput& latest, double now, double dt);

  [[nodiscard]] const Shaped& output() const { return out_; }
  [[nodiscard]] const VelocityCommandStatus& status() const { return status_; }

 private:
  VelocityCommandLimits limits_{};
  Shaped out_{};
  VelocityCommandStatus status_{};
};

}  // namespace rmpwbc::control
