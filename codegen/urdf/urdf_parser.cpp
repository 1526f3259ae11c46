// URDF reader for rmpwbc-codegen and the reference model. Strict on purpose: a robot description is the single
// source of truth for the controller and the simulator, so anything doubtful stops the build with a message
// that names the file, the element and the problem.
#include <sys/stat.h>
#include <tinyxml2.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "codegen/urdf/robot_tree.hpp"

namespace rmpwbc::codegen {

bool RobotTree::supports(int body, int joint) const {
  for (int b = body; b > 0; b = bodies[static_cast<std::size_t>(b)].parent) {
    if (b == joint + 1) return true;
  }
  return false;
}

namespace {

using tinyxml2::XMLElement;

struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  [[nodiscard]] Pose operator*(const Pose& o) const {
    return Pose{rotation * o.rotation, rotation * o.translation + translation};
  }
};

struct LinkInfo {
  const XMLElement* element = nullptr;
  std::string name;
  bool has_inertial = false;
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the com, link axes
  std::vector<TreeCapsule> capsules;                  // in link coordinates
  double sphere_radius = -1.0;                        // first <sphere> collision, if any
};

struct JointInfo {
  const XMLElement* element = nullptr;
  std::string name, type, parent, child;
  Pose origin;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double lower = 0.0, upper = 0.0, effort = 0.0, velocity = 0.0, damping = 0.0, friction = 0.0;
};

struct TransmissionInfo {
  double gear_ratio = 0.0, actuator_ratio = 0.0, rotor_inertia = 0.0;
  std::string actuator;
};

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const XMLElement* where, const std::string& what, const std::string& problem) const {
    std::ostringstream s;
    s << source_;
    if (where != nullptr) s << ":" << where->GetLineNum();
    s << ": " << what << ": " << problem;
    throw UrdfError(s.str());
  }

  static std::string describe(const XMLElement* e) {
    std::string d = std::string("<") + e->Name() + ">";
    const char* n = e->Attribute("name");
    if (n != nullptr) d += " '" + std::string(n) + "'";
    return d;
  }

  std::string requireAttribute(const XMLElement* e, const char* attr, const std::string& what) const {
    const char* v = e->Attribute(attr);
    if (v == nullptr) fail(e, what, std::string("missing attribute '") + attr + "'");
    return v;
  }

  // Parses whitespace-separated numbers; exactly `count` of them, all finite.
  std::vector<double> parseNumbers(const std::string& text, std::size_t count, const XMLElement* e,
                                   const std::string& what) const {
    std::vector<double> out;
    const char* p = text.c_str();
    while (true) {
      while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
      if (*p == '\0') break;
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(p, &end);
      const bool separated = *end == '\0' || *end == ' ' || *end == '\t' || *end == '\n' || *end == '\r';
      if (end == p || !separated || errno == ERANGE || !std::isfinite(x)) {
        fail(e, what, "malformed number in '" + text + "'");
      }
      out.push_back(x);
      p = end;
    }
    if (out.size() != count) {
      fail(e, what, "expected " + std::to_string(count) + " number(s), got " + std::to_string(out.size()) +
                        " in '" + text + "'");
    }
    return out;
  }

  double numberAttribute(const XMLElement* e, const char* attr, const std::string& what) const {
    return parseNumbers(requireAttribute(e, attr, what), 1, e, what + " attribute '" + attr + "'")[0];
  }
  double numberAttributeOr(const XMLElement* e, const char* attr, double fallback, const std::string& what) const {
    if (e->Attribute(attr) == nullptr) return fallback;
    return numberAttribute(e, attr, what);
  }
  Eigen::Vector3d vectorAttributeOr(const XMLElement* e, const char* attr, const Eigen::Vector3d& fallback,
                                    const std::string& what) const {
    if (e == nullptr || e->Attribute(attr) == nullptr) return fallback;
    const auto v = parseNumbers(e->Attribute(attr), 3, e, what + " attribute '" + attr + "'");
    return {v[0], v[1], v[2]};
  }
  double elementNumber(const XMLElement* parent, const char* child, const std::string& what) const {
    const XMLElement* c = parent->FirstChildElement(child);
    if (c == nullptr) fail(parent, what, std::string("missing <") + child + ">");
    const char* t = c->GetText();
    if (t == nullptr) fail(c, what, std::string("empty <") + child + ">");
    return parseNumbers(t, 1, c, what + " <" + child + ">")[0];
  }

  // URDF <origin xyz rpy>: rotation Rz(yaw) Ry(pitch) Rx(roll).
  Pose parseOrigin(const XMLElement* parent, const std::string& what) const {
    const XMLElement* o = parent->FirstChildElement("origin");
    Pose pose;
    if (o == nullptr) return pose;
    pose.translation = vectorAttributeOr(o, "xyz", Eigen::Vector3d::Zero(), what + " <origin>");
    const Eigen::Vector3d rpy = vectorAttributeOr(o, "rpy", Eigen::Vector3d::Zero(), what + " <origin>");
    pose.rotation = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
    return pose;
  }

  void checkInertia(const XMLElement* e, const std::string& what, const Eigen::Matrix3d& inertia) const {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
    const Eigen::Vector3d l = eig.eigenvalues();
    std::ostringstream ls;
    ls.precision(6);
    ls << "(" << l[0] << ", " << l[1] << ", " << l[2] << ")";
    if (l[0] <= 0.0) fail(e, what, "inertia is not positive definite, principal moments " + ls.str());
    const double tol = 1e-12 * l.sum();
    if (l[0] + l[1] < l[2] - tol) {
      fail(e, what, "inertia violates the triangle inequality (I1 + I2 >= I3), principal moments " + ls.str());
    }
  }

  LinkInfo parseLink(const XMLElement* e) const {
    LinkInfo link;
    link.element = e;
    link.name = requireAttribute(e, "name", "<link>");
    const std::string what = "link '" + link.name + "'";
    if (const XMLElement* in = e->FirstChildElement("inertial")) {
      const std::string iw = what + " <inertial>";
      link.has_inertial = true;
      const Pose origin = parseOrigin(in, iw);
      const XMLElement* m = in->FirstChildElement("mass");
      if (m == nullptr) fail(in, iw, "missing <mass>");
      link.mass = numberAttribute(m, "value", iw + " <mass>");
      if (link.mass <= 0.0) fail(m, iw + " <mass>", "mass must be positive");
      const XMLElement* i = in->FirstChildElement("inertia");
      if (i == nullptr) fail(in, iw, "missing <inertia>");
      const std::string ww = iw + " <inertia>";
      const double ixx = numberAttribute(i, "ixx", ww), ixy = numberAttribute(i, "ixy", ww),
                   ixz = numberAttribute(i, "ixz", ww), iyy = numberAttribute(i, "iyy", ww),
                   iyz = numberAttribute(i, "iyz", ww), izz = numberAttribute(i, "izz", ww);
      Eigen::Matrix3d inertia;
      inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
      checkInertia(i, ww, inertia);
      link.com = origin.translation;
      link.inertia = origin.rotation * inertia * origin.rotation.transpose();
    }
    for (const XMLElement* c = e->FirstChildElement("collision"); c != nullptr;
         c = c->NextSiblingElement("collision")) {
      const std::string cw = what + " <collision>";
      const XMLElement* g = c->FirstChildElement("geometry");
      if (g == nullptr) fail(c, cw, "missing <geometry>");
      if (const XMLElement* cap = g->FirstChildElement("capsule")) {
        TreeCapsule capsule;
        const char* n = c->Attribute("name");
        if (n == nullptr) fail(c, cw, "a capsule needs a name (attribute 'name' on <collision>)");
        capsule.name = n;
        const std::string capw = "link '" + link.name + "' capsule '" + capsule.name + "'";
        capsule.radius = numberAttribute(cap, "radius", capw);
        const double length = numberAttribute(cap, "length", capw);
        if (capsule.radius <= 0.0) fail(cap, capw, "radius must be positive");
        if (length < 0.0) fail(cap, capw, "length must not be negative");
        const Pose origin = parseOrigin(c, capw);
        const Eigen::Vector3d z = origin.rotation.col(2);
        capsule.p0 = origin.translation - 0.5 * length * z;
        capsule.p1 = origin.translation + 0.5 * length * z;
        link.capsules.push_back(capsule);
      } else if (const XMLElement* sphere = g->FirstChildElement("sphere")) {
        const double r = numberAttribute(sphere, "radius", what + " <sphere>");
        if (r < 0.0) fail(sphere, what + " <sphere>", "radius must not be negative");
        if (link.sphere_radius < 0.0) link.sphere_radius = r;
      }
      // Other shapes (box, cylinder, mesh) are for visualisation and are ignored.
    }
    return link;
  }

  JointInfo parseJoint(const XMLElement* e) const {
    JointInfo j;
    j.element = e;
    j.name = requireAttribute(e, "name", "<joint>");
    const std::string what = "joint '" + j.name + "'";
    j.type = requireAttribute(e, "type", what);
    if (j.type != "revolute" && j.type != "fixed") {
      fail(e, what, "unsupported joint type '" + j.type + "' (only 'revolute' and 'fixed' are accepted)");
    }
    const XMLElement* p = e->FirstChildElement("parent");
    if (p == nullptr) fail(e, what, "missing <parent>");
    j.parent = requireAttribute(p, "link", what + " <parent>");
    const XMLElement* c = e->FirstChildElement("child");
    if (c == nullptr) fail(e, what, "missing <child>");
    j.child = requireAttribute(c, "link", what + " <child>");
    j.origin = parseOrigin(e, what);
    if (j.type == "revolute") {
      const XMLElement* a = e->FirstChildElement("axis");
      j.axis = vectorAttributeOr(a, "xyz", Eigen::Vector3d::UnitX(), what + " <axis>");
      if (j.axis.norm() < 1e-9) fail(a, what + " <axis>", "axis must not be zero");
      j.axis.normalize();
      const XMLElement* l = e->FirstChildElement("limit");
      if (l == nullptr) fail(e, what, "a revolute joint needs <limit lower upper effort velocity>");
      j.lower = numberAttribute(l, "lower", what + " <limit>");
      j.upper = numberAttribute(l, "upper", what + " <limit>");
      j.effort = numberAttribute(l, "effort", what + " <limit>");
      j.velocity = numberAttribute(l, "velocity", what + " <limit>");
      if (!(j.lower <= j.upper)) fail(l, what + " <limit>", "lower is above upper");
      if (j.effort <= 0.0 || j.velocity <= 0.0) fail(l, what + " <limit>", "effort and velocity must be positive");
      if (const XMLElement* dyn = e->FirstChildElement("dynamics")) {
        j.damping = numberAttributeOr(dyn, "damping", 0.0, what + " <dynamics>");
        j.friction = numberAttributeOr(dyn, "friction", 0.0, what + " <dynamics>");
        if (j.damping < 0.0 || j.friction < 0.0) {
          fail(dyn, what + " <dynamics>", "damping and friction must not be negative");
        }
      }
    }
    return j;
  }

  TransmissionInfo parseTransmission(const XMLElement* e, std::string& joint) const {
    const std::string name = requireAttribute(e, "name", "<transmission>");
    const std::string what = "transmission '" + name + "'";
    const XMLElement* j = e->FirstChildElement("joint");
    if (j == nullptr) fail(e, what, "missing <joint name=...>");
    joint = requireAttribute(j, "name", what + " <joint>");
    const XMLElement* a = e->FirstChildElement("actuator");
    if (a == nullptr) fail(e, what, "missing <actuator>");
    if (a->NextSiblingElement("actuator") != nullptr) fail(e, what, "more than one <actuator>");
    const std::string aw = what + " <actuator>";
    TransmissionInfo t;
    t.gear_ratio = elementNumber(a, "mechanicalReduction", aw);
    t.actuator_ratio = elementNumber(a, "actuatorReduction", aw);
    t.rotor_inertia = elementNumber(a, "rotorInertia", aw);
    const XMLElement* m = a->FirstChildElement("model");
    if (m == nullptr || m->GetText() == nullptr) fail(a, aw, "missing <model> (actuator model name)");
    t.actuator = m->GetText();
    if (t.gear_ratio <= 0.0 || t.actuator_ratio <= 0.0) fail(a, aw, "reductions must be positive");
    if (t.rotor_inertia < 0.0) fail(a, aw, "rotorInertia must not be negative");
    return t;
  }

  RobotTree parse(const std::string& xml) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
      std::ostringstream s;
      s << source_ << ":" << doc.ErrorLineNum() << ": malformed XML: " << doc.ErrorStr();
      throw UrdfError(s.str());
    }
    const XMLElement* robot = doc.FirstChildElement("robot");
    if (robot == nullptr) fail(nullptr, "document", "no <robot> element");
    RobotTree tree;
    tree.source = source_;
    tree.name = requireAttribute(robot, "name", "<robot>");

    std::map<std::string, LinkInfo> links;
    std::vector<std::string> link_order;
    for (const XMLElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
      LinkInfo l = parseLink(e);
      if (links.count(l.name) != 0) fail(e, "link '" + l.name + "'", "duplicate link name");
      link_order.push_back(l.name);
      links.emplace(l.name, std::move(l));
    }
    if (links.empty()) fail(robot, "<robot>", "no <link> elements");

    std::vector<JointInfo> joints;
    std::map<std::string, std::size_t> joint_of_child;
    std::set<std::string> joint_names;
    for (const XMLElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
      JointInfo j = parseJoint(e);
      const std::string what = "joint '" + j.name + "'";
      if (!joint_names.insert(j.name).second) fail(e, what, "duplicate joint name");
      if (links.count(j.parent) == 0) fail(e, what, "parent link '" + j.parent + "' does not exist");
      if (links.count(j.child) == 0) fail(e, what, "child link '" + j.child + "' does not exist");
      if (j.parent == j.child) fail(e, what, "link '" + j.child + "' is its own parent (a loop)");
      if (joint_of_child.count(j.child) != 0) {
        fail(e, what,
             "link '" + j.child + "' already has a parent joint (a kinematic loop; only trees are supported)");
      }
      joint_of_child[j.child] = joints.size();
      joints.push_back(std::move(j));
    }

    // The root: the only link without a parent joint. Everything must hang from it (no loops).
    std::vector<std::string> roots;
    for (const auto& n : link_order) {
      if (joint_of_child.count(n) == 0) roots.push_back(n);
    }
    if (roots.empty()) fail(robot, "<robot>", "every link has a parent: the joints form a loop");
    if (roots.size() > 1) {
      fail(links.at(roots[1]).element, "link '" + roots[1] + "'",
           "has no parent joint, but '" + roots[0] + "' is already the root (a missing parent?)");
    }
    for (const auto& n : link_order) {
      std::string cur = n;
      std::size_t steps = 0;
      while (joint_of_child.count(cur) != 0) {
        cur = joints[joint_of_child.at(cur)].parent;
        if (++steps > joints.size()) {
          fail(links.at(n).element, "link '" + n + "'", "lies on a kinematic loop (it never reaches the root)");
        }
      }
    }

    std::map<std::string, TransmissionInfo> transmissions;
    for (const XMLElement* e = robot->FirstChildElement("transmission"); e;
         e = e->NextSiblingElement("transmission")) {
      std::string joint;
      TransmissionInfo t = parseTransmission(e, joint);
      const std::string what = "transmission '" + std::string(e->Attribute("name")) + "'";
      if (joint_names.count(joint) == 0) fail(e, what, "joint '" + joint + "' does not exist");
      if (transmissions.count(joint) != 0) fail(e, what, "joint '" + joint + "' already has a transmission");
      transmissions.emplace(joint, t);
    }

    // Walk the tree depth first, children in document order of their joints. Moving bodies get indices in
    // that order; fixed links are merged into the moving body that carries them.
    const LinkInfo& root = links.at(roots[0]);
    if (!root.has_inertial) fail(root.element, "link '" + root.name + "'", "the floating base needs an <inertial>");
    struct MassAccumulator {
      double mass = 0.0;
      Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
      Eigen::Matrix3d origin_inertia = Eigen::Matrix3d::Zero();  // about the body origin
    };
    std::vector<MassAccumulator> accumulators;
    std::vector<std::vector<TreeCapsule>> body_capsules;
    struct PendingFrame {
      TreeFrame frame;
      const XMLElement* element;
    };
    std::vector<PendingFrame> link_frames;
    std::map<std::string, std::size_t> frame_of_link;
    std::vector<double> sphere_radius_of_frame;

    auto addLinkToBody = [&](const LinkInfo& l, int body, const Pose& pose) {
      if (l.has_inertial) {
        MassAccumulator& a = accumulators[static_cast<std::size_t>(body)];
        const Eigen::Vector3d c = pose.rotation * l.com + pose.translation;
        const Eigen::Matrix3d ic = pose.rotation * l.inertia * pose.rotation.transpose();
        a.mass += l.mass;
        a.first_moment += l.mass * c;
        a.origin_inertia += ic + l.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
      }
      for (TreeCapsule cap : l.capsules) {
        cap.body = body;
        cap.p0 = pose.rotation * cap.p0 + pose.translation;
        cap.p1 = pose.rotation * cap.p1 + pose.translation;
        body_capsules[static_cast<std::size_t>(body)].push_back(cap);
      }
    };

    std::multimap<std::string, std::size_t> children;  // parent link -> joints, document order kept
    for (std::size_t k = 0; k < joints.size(); ++k) children.emplace(joints[k].parent, k);

    std::function<void(const std::string&, int, const Pose&)> visit = [&](const std::string& link_name, int body,
                                                                          const Pose& pose_in_body) {
      auto range = children.equal_range(link_name);
      for (auto it = range.first; it != range.second; ++it) {
        const JointInfo& j = joints[it->second];
        const LinkInfo& child = links.at(j.child);
        const Pose joint_pose = pose_in_body * j.origin;
        if (j.type == "fixed") {
          if (!child.has_inertial && child.capsules.empty() && children.count(child.name) == 0) {
            frame_of_link[child.name] = link_frames.size();
            link_frames.push_back({TreeFrame{child.name, body, joint_pose.translation}, child.element});
            sphere_radius_of_frame.push_back(child.sphere_radius);
          } else if (!child.has_inertial && children.count(child.name) == 0) {
            fail(child.element, "link '" + child.name + "'", "a massless fixed link may carry no capsule");
          }
          addLinkToBody(child, body, joint_pose);
          visit(child.name, body, joint_pose);
          continue;
        }
        if (!child.has_inertial) {
          fail(child.element, "link '" + child.name + "'",
               "missing <inertial> (it is moved by revolute joint '" + j.name + "')");
        }
        const auto t = transmissions.find(j.name);
        if (t == transmissions.end()) {
          fail(j.element, "joint '" + j.name + "'", "no <transmission> names this joint (gear ratio, rotor inertia)");
        }
        TreeBody b;
        b.name = child.name;
        b.parent = body;
        b.joint_name = j.name;
        b.joint_translation = joint_pose.translation;
        b.joint_rotation = joint_pose.rotation;
        b.axis = j.axis;
        b.position_lower = j.lower;
        b.position_upper = j.upper;
        b.velocity_limit = j.velocity;
        b.effort_limit = j.effort;
        b.damping = j.damping;
        b.friction = j.friction;
        b.gear_ratio = t->second.gear_ratio;
        b.actuator_ratio = t->second.actuator_ratio;
        b.rotor_inertia = t->second.rotor_inertia;
        b.actuator = t->second.actuator;
        const int index = static_cast<int>(tree.bodies.size());
        tree.bodies.push_back(b);
        accumulators.emplace_back();
        body_capsules.emplace_back();
        addLinkToBody(child, index, Pose{});
        visit(child.name, index, Pose{});
      }
    };

    TreeBody base;
    base.name = root.name;
    tree.bodies.push_back(base);
    accumulators.emplace_back();
    body_capsules.emplace_back();
    addLinkToBody(root, 0, Pose{});
    visit(root.name, 0, Pose{});

    for (const auto& [joint, t] : transmissions) {
      for (const auto& j : joints) {
        if (j.name == joint && j.type != "revolute") {
          fail(j.element, "joint '" + joint + "'", "has a <transmission> but is not revolute");
        }
      }
    }

    // Finish the bodies' inertia (centre of mass, inertia about it) and check it again after merging.
    tree.total_mass = 0.0;
    for (std::size_t k = 0; k < tree.bodies.size(); ++k) {
      TreeBody& b = tree.bodies[k];
      const MassAccumulator& a = accumulators[k];
      b.mass = a.mass;
      b.com = a.first_moment / a.mass;
      b.inertia = a.origin_inertia - a.mass * (b.com.squaredNorm() * Eigen::Matrix3d::Identity() - b.com * b.com.transpose());
      b.inertia = 0.5 * (b.inertia + b.inertia.transpose()).eval();
      checkInertia(links.at(b.name).element, "body '" + b.name + "' (after merging fixed links)", b.inertia);
      tree.total_mass += b.mass;
    }

    // Rounding noise of rpy angles (e.g. 1e-17 for a rotation by pi) is snapped to exact zeros, so the generator
    // sees the zeros the description means and can drop the arithmetic on them.
    auto snap = [](auto& m) {
      for (Eigen::Index k = 0; k < m.size(); ++k) {
        if (std::abs(m.data()[k]) < 1e-14) m.data()[k] = 0.0;
      }
    };
    for (auto& b : tree.bodies) {
      snap(b.joint_translation);
      snap(b.joint_rotation);
      snap(b.com);
      snap(b.inertia);
    }
    for (auto& f : link_frames) snap(f.frame.position);
    for (auto& caps : body_capsules) {
      for (auto& c : caps) {
        snap(c.p0);
        snap(c.p1);
      }
    }
    for (const auto& f : link_frames) tree.frames.push_back(f.frame);
    for (const auto& caps : body_capsules) {
      for (const auto& c : caps) {
        tree.capsules.push_back(c);
        tree.frames.push_back(TreeFrame{c.name + "_p0", c.body, c.p0});
        tree.frames.push_back(TreeFrame{c.name + "_p1", c.body, c.p1});
      }
    }
    std::set<std::string> names;
    for (const auto& f : tree.frames) {
      if (!names.insert(f.name).second) fail(robot, "frame '" + f.name + "'", "duplicate frame name");
    }

    bool first_foot = true;
    for (const XMLElement* e = robot->FirstChildElement("foot"); e; e = e->NextSiblingElement("foot")) {
      const std::string l = requireAttribute(e, "link", "<foot>");
      const auto f = frame_of_link.find(l);
      if (f == frame_of_link.end()) {
        fail(e, "<foot link='" + l + "'>", "the link must exist and be a massless link on a fixed joint");
      }
      const double r = std::max(0.0, sphere_radius_of_frame[f->second]);
      if (!first_foot && r != tree.foot_radius) fail(e, "<foot link='" + l + "'>", "all feet need the same radius");
      tree.foot_radius = r;
      first_foot = false;
      tree.foot_frames.push_back(static_cast<int>(f->second));
    }
    if (tree.foot_frames.empty()) fail(robot, "<robot>", "no <foot link=...> element");
    if (tree.bodies.size() < 2) fail(robot, "<robot>", "no revolute joints");
    return tree;
  }

 private:
  std::string source_;
};

}  // namespace

RobotTree parseUrdfString(const std::string& xml, const std::string& source) { return Parser(source).parse(xml); }

RobotTree parseUrdfFile(const std::string& path) {
  // stat first: a directory opens and reads as empty (then "malformed XML" misleads), /dev/zero never ends.
  constexpr std::size_t kMaxUrdfBytes = 16u << 20;  // Pat's URDF is 20 kB; meshes are referenced, not inlined
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) throw UrdfError(path + ": cannot open the file");
  if (S_ISDIR(info.st_mode)) throw UrdfError(path + ": is a directory, not a URDF file");
  if (!S_ISREG(info.st_mode)) throw UrdfError(path + ": is not a regular file (a device, pipe or socket)");
  if (static_cast<std::size_t>(info.st_size) > kMaxUrdfBytes) {
    throw UrdfError(path + ": " + std::to_string(info.st_size) + " bytes, more than the 16 MiB a URDF may have");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UrdfError(path + ": cannot open the file");
  std::string text(kMaxUrdfBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxUrdfBytes) throw UrdfError(path + ": more than the 16 MiB a URDF may have");
  return parseUrdfString(text, path);
}

}  // namespace rmpwbc::codegen
