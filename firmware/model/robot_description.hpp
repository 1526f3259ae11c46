// The constant description table of a robot, emitted by the code generator from the URDF.
//
// This is the single source of truth shared by the controller's generated dynamics and the simulator, which
// builds its ODE bodies from it. Plain aggregates of doubles and C strings so a generated table is a constexpr
// object with no start-up code and no allocation.
#pragma once

#include <array>
#include <cstddef>

namespace rmpwbc::model {

// Rotations are row-major 3x3; vectors are (x, y, z). Units SI throughout.
using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;

// One rigid body of the kinematic tree. Body 0 is the floating base; every other body hangs from its parent on
// one revolute joint (the only joint type the generator accepts besides fixed joints, which it merges away).
struct BodyDescription {
  const char* name;
  int parent;                  // index of the parent body; -1 for the floating base
  const char* joint_name;      // "" for the floating base
  // Pose of the joint frame in the parent body frame at zero joint angle. The child body frame coincides with
  // the joint frame rotated about `axis` by the joint angle.
  Vec3 joint_translation;
  Mat3 joint_rotation;
  Vec3 axis;                   // unit joint axis in the child (= joint) frame
  double position_lower;       // rad
  double position_upper;       // rad
  double velocity_limit;       // rad/s, magnitude
  double effort_limit;         // N m, magnitude, at the joint (after all reductions)
  double damping;              // N m s/rad, viscous joint friction
  double friction;             // N m, dry (Coulomb) joint friction
  // Inertial properties in the body frame.
  double mass;                 // kg
  Vec3 com;                    // centre of mass in the body frame
  Mat3 inertia;                // rotational inertia about the centre of mass, body-frame axes, symmetric
  // Transmission (from the URDF <transmission>): joint torque = gear_ratio * motor torque.
  double gear_ratio;           // total reduction from rotor to joint (actuator gearbox times any belt)
  double actuator_ratio;       // the part of gear_ratio inside the actuator; gear_ratio / actuator_ratio is external
  double rotor_inertia;        // kg m^2 about the rotor spin axis; reflected as gear_ratio^2 * rotor_inertia
  const char* actuator;        // actuator model name, e.g. "AK80-9"; "" for the base
};

// A capsule: the set of points within `radius` of the segment p0-p1, fixed to a body.
struct CapsuleDescription {
  const char* name;
  int body;
  Vec3 p0;                     // segment end points in the body frame
  Vec3 p1;
  double radius;               // m
};

// A named point fixed to a body (feet, capsule end points, markers).
struct FrameDescription {
  const char* name;
  int body;
  Vec3 position;               // in the body frame
};

template <std::size_t kBodies, std::size_t kFrames, std::size_t kCapsules, std::size_t kFeet>
struct RobotDescription {
  const char* name;
  std::array<BodyDescription, kBodies> bodies;
  std::array<FrameDescription, kFrames> frames;
  std::array<CapsuleDescription, kCapsules> capsules;
  std::array<int, kFeet> foot_frames;   // indices into `frames`, in the robot's leg order (left first)
  double foot_radius;                   // m; the simulator's contact sphere; 0 means an ideal point
  double total_mass;                    // kg, sum of body masses
};

}  // namespace rmpwbc::model
