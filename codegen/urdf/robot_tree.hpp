// The robot as the code generator and the reference implementation see it: a kinematic tree of rigid bodies on
// revolute joints hanging from a floating base, with fixed links already merged away, read from a URDF.
//
// Host-side only (start-up / build time): std::string, std::vector and exceptions are fine here.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace rmpwbc::codegen {

// Any problem with the robot description. The message names the file, the element and the problem.
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TreeBody {
  std::string name;            // the URDF link that carries the body's frame
  int parent = -1;             // body index; -1 for the floating base (body 0)
  std::string joint_name;      // "" for the base
  // Joint frame in the parent body frame at zero angle; the body frame is the joint frame rotated about `axis`.
  Eigen::Vector3d joint_translation = Eigen::Vector3d::Zero();
  Eigen::Matrix3d joint_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, in the body (= joint) frame
  double position_lower = 0.0, position_upper = 0.0, velocity_limit = 0.0, effort_limit = 0.0;
  double damping = 0.0, friction = 0.0;
  // Inertia of the body and every massive fixed link merged into it, in the body frame.
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass
  // Transmission.
  double gear_ratio = 1.0, actuator_ratio = 1.0, rotor_inertia = 0.0;
  std::string actuator;
};

struct TreeFrame {
  std::string name;
  int body = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct TreeCapsule {
  std::string name;
  int body = 0;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), p1 = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct RobotTree {
  std::string name;            // the <robot name="...">
  std::string source;          // file the tree was read from
  std::vector<TreeBody> bodies;      // body 0 = floating base; body j+1 is moved by joint j; parents first
  std::vector<TreeFrame> frames;     // massless fixed links, then each capsule's p0 and p1 ("<capsule>_p0")
  std::vector<TreeCapsule> capsules;
  std::vector<int> foot_frames;      // indices into frames, in the order of the <foot> elements
  double foot_radius = 0.0;
  double total_mass = 0.0;

  [[nodiscard]] int numJoints() const { return static_cast<int>(bodies.size()) - 1; }
  // True if joint j (moving body j+1) lies on the path from the base to `body`.
  [[nodiscard]] bool supports(int body, int joint) const;
};

// Reads a URDF file; throws UrdfError on any problem (unreadable file, malformed XML or number, unknown joint
// type, missing inertial or transmission field, loops, missing parents, non-physical inertia, ...).
RobotTree parseUrdfFile(const std::string& path);
// The same from text; `source` names it in error messages.
RobotTree parseUrdfString(const std::string& xml, const std::string& source);

}  // namespace rmpwbc::codegen
