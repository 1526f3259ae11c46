// The fixed-size face of the ODE world: vectors sized at compile time from the robot description, as the
// controller's types are. All the work is done by OdeWorld (ode_world.hpp, which documents frames, joints,
// rotor inertia and contacts); this template only checks sizes and maps Eigen vectors.
//
//   static constexpr auto& kDesc = rmpwbc::robots::Pat::kDescription;
//   auto world = rmpwbc::sim::makeWorld(kDesc, settings);   // SimWorld<7, ...>
//   world.setState(q, v); world.setJointTorques(tau); world.step(); world.getState(q, v);
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "firmware/model/robot_description.hpp"
#include "sim_host/world/ode_world.hpp"

namespace rmpwbc::sim {

template <std::size_t kBodies, std::size_t kFrames, std::size_t kCapsules, std::size_t kFeet>
class SimWorld {
 public:
  static_assert(kBodies >= 1, "a robot has at least its floating base");
  static constexpr int kNumBodies = static_cast<int>(kBodies);
  static constexpr int kNumJoints = static_cast<int>(kBodies) - 1;
  static constexpr int kNumFeet = static_cast<int>(kFeet);
  static constexpr int kNumCapsules = static_cast<int>(kCapsules);
  static constexpr int kNq = 7 + kNumJoints;
  static constexpr int kNv = 6 + kNumJoints;
  using Description = model::RobotDescription<kBodies, kFrames, kCapsules, kFeet>;
  using ConfigVector = Eigen::Matrix<double, kNq, 1>;
  using TangentVector = Eigen::Matrix<double, kNv, 1>;
  using JointVector = Eigen::Matrix<double, kNumJoints, 1>;

  SimWorld(const Description& description, const WorldSettings& settings)
      : description_(description), world_(viewOf(description_), settings) {}

  void setState(const ConfigVector& q, const TangentVector& v) { world_.setState(q.data(), v.data()); }
  void getState(ConfigVector& q, TangentVector& v) const { world_.getState(q.data(), v.data()); }
  void setJointTorques(const JointVector& tau) { world_.setJointTorques(tau.data()); }
  bool addBasePush(const BasePush& push) { return world_.addBasePush(push); }
  void clearBasePushes() { world_.clearBasePushes(); }
  void step() { world_.step(); }
  [[nodiscard]] double time() const { return world_.time(); }
  [[nodiscard]] double timeStep() const { return world_.settings().time_step; }

  [[nodiscard]] const Description& description() const { return description_; }
  [[nodiscard]] OdeWorld& core() { return world_; }
  [[nodiscard]] const OdeWorld& core() const { return world_; }

 private:
  Description description_;  // a copy: the world never depends on the caller's storage
  OdeWorld world_;
};

template <std::size_t kBodies, std::size_t kFrames, std::size_t kCapsules, std::size_t kFeet>
SimWorld<kBodies, kFrames, kCapsules, kFeet> makeWorld(
    const model::RobotDescription<kBodies, kFrames, kCapsules, kFeet>& description, const WorldSettings& settings) {
  return SimWorld<kBodies, kFrames, kCapsules, kFeet>(description, settings);
}

}  // namespace rmpwbc::sim
