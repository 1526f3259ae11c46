// The ODE world of one robot on flat ground, built from its description table. Run-time sized core behind the
// fixed-size facade SimWorld<...> (sim_world.hpp); ODE itself stays inside ode_world.cpp.
//
// Frames. The description gives each body a frame at its joint and a centre of mass `com` in that frame; ODE
// requires a body's frame to be at its centre of mass. So each ODE body is placed at p_frame + R com with the
// orientation of the description frame (axes unchanged, so the description's inertia, given about the CoM in body
// axes, is passed to ODE as is), and every geometry is attached with an offset relative to the CoM
// (p_local - com). State conversions (setState/getState) shift between the two with v_com = v_frame + w x (R com).
//
// Joints. Hinges are created with all bodies at the zero configuration, so ODE's hinge angle zero is the model's
// zero; each hinge is attached (child, parent), so ODE's angle, rate and torque are the model's joint angle, rate
// and joint torque (torque acts positively on the child about the axis). Limits map to dParamLoStop/HiStop
// (clamped to ODE's (-pi, pi)).
//
// Reflected rotor inertia. The generated model puts gear^2 * I_rotor on the joint diagonal of M (the rotor's
// gyroscopic coupling with the carrying link neglected). ODE has no such term, and for Pat it matters (the knee's
// reflected 0.012 kg m^2 is 25 times the shank's own inertia about the knee). We add it exactly in that form with
// ODE's joint motor row: target velocity = the joint rate at the start of the step, unbounded force and
// CFM = h / I_reflected. ODE then solves  J v+ = qd- - CFM lambda, i.e. the motor row's torque is
// lambda = -I_reflected (qd+ - qd-) / h, the reaction of a joint-space inertia, implicitly in the step like every
// other constraint (stable for any ratio of rotor to link inertia). When a joint sits on a stop the row is switched
// off for that step (ODE cannot combine an unbounded motor with a stop row).
//
// Joint friction. Viscous `damping` (explicit, -b qd) and dry `friction` (explicit, -f sat(qd / 0.05 rad/s), a
// linear band around zero so it cannot chatter) from the description, both optional. Off when the emulated
// motors (sim_host/motors) drive the joints: they apply the joint friction themselves.
//
// Contacts. Feet are spheres (radius = the description's foot_radius, at least 5 mm so ODE has a shape) centred on
// the foot frames; link capsules come from the description; an optional box for the base. All of them collide
// with the ground plane z = 0 only: robot-robot pairs are never turned into contact joints (the self-collision
// detector reports them instead). Contact joints are created each step from a fixed contact array and a fixed
// feedback array (at most kMaxContacts).
//
// Stepping: dWorldStep (the exact Dantzig LCP, bit-reproducible; QuickStep's randomised ordering is not), fixed
// step, one self-threaded threading implementation per world so several worlds can be stepped on different
// threads at once.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

#include "sim_host/world/contact_model.hpp"
#include "sim_host/world/description_view.hpp"

namespace rmpwbc::sim {

struct WorldSettings {
  double time_step = 0.0005;                       // s, the physics step
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};        // m/s^2, world frame
  ContactParameters contact;
  bool ground = true;                              // the plane z = 0
  // The base held where setState puts it (ODE kinematic body: infinite mass, moves only with the velocity
  // setState gives it, normally zero), e.g. a robot welded to a test stand. Its joints see the weld's reaction.
  bool fixed_base = false;
  bool joint_limits = true;
  bool joint_friction = true;                      // description damping + dry friction
  bool rotor_inertia = true;                       // reflected rotor inertia (see above)
  Eigen::Vector3d base_box_size{0.0, 0.0, 0.0};    // m; a box on the base; zero: no base geometry
  Eigen::Vector3d base_box_center{0.0, 0.0, 0.0};  // m, in the base frame (Pat's URDF: the base origin)
  double min_foot_radius = 0.005;                  // m
  double world_erp = 0.2;                          // hinge drift correction
  double world_cfm = 1e-10;
};

// One scheduled external force on the base, applied at the base centre of mass during [start, start + duration).
struct BasePush {
  Eigen::Vector3d force_world{0.0, 0.0, 0.0};  // N
  double start = 0.0;                          // s
  double duration = 0.0;                       // s
};

class OdeWorld {
 public:
  static constexpr int kMaxContacts = 64;
  static constexpr int kMaxPushes = 8;
  static constexpr int kMaxFeet = 8;

  OdeWorld(const DescriptionView& description, const WorldSettings& settings);  // throws on a bad description
  ~OdeWorld();
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  [[nodiscard]] int numBodies() const;
  [[nodiscard]] int numJoints() const;
  [[nodiscard]] int numFeet() const;
  [[nodiscard]] const WorldSettings& settings() const;

  // q = [p_W, quat (x, y, z, w), joints] (nq = 7 + joints), v = [v_base body frame, w_base body frame, rates].
  // The quaternion is normalised. Time, torques and pushes are left as they are.
  void setState(const double* q, const double* v);
  void getState(double* q, double* v) const;

  // Joint torques held (zero-order) until the next call. Size numJoints().
  void setJointTorques(const double* tau);
  // Returns false if the schedule is full (kMaxPushes).
  bool addBasePush(const BasePush& push);
  void clearBasePushes();

  // One physics step of settings().time_step.
  void step();
  [[nodiscard]] double time() const;            // s, = steps * time_step (no accumulation drift)
  [[nodiscard]] std::int64_t stepCount() const;
  void setTime(std::int64_t step_count);

  // Pose of a body's description frame (not its CoM): origin in world, rotation body to world.
  void bodyPose(int body, Eigen::Vector3d& origin_world, Eigen::Matrix3d& rotation) const;
  // World-frame linear acceleration of the base frame origin over the last step (finite difference of ODE's
  // velocities; what an IMU at the base origin measures, minus gravity).
  [[nodiscard]] Eigen::Vector3d baseAcceleration() const;

  // Ground reaction force on each foot (world frame, N) in the last step; zero if the foot is not in contact.
  [[nodiscard]] Eigen::Vector3d footForce(int foot) const;
  [[nodiscard]] bool footInContact(int foot) const;
  // Contact points in the last step, and those on geometry other than the feet (knees, shanks, base: a fall).
  [[nodiscard]] int contactCount() const;
  [[nodiscard]] int nonFootContactCount() const;
  // Contacts the fixed array could not hold in the last step (should stay zero; a design check).
  [[nodiscard]] int droppedContactCount() const;
  // The joint torque actually applied in the last step by the commanded torque (excluding friction).
  [[nodiscard]] double appliedJointTorque(int joint) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rmpwbc::sim
