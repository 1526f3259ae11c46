#include "sim_host/world/ode_world.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim_host/world/ode_runtime.hpp"

namespace rmpwbc::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFrictionVelocityBand = 0.05;  // rad/s, linear band of the dry-friction model
constexpr double kRotorRowForceBound = 1.0e6;   // N m; "unbounded" but finite (see the stop handling)

Eigen::Matrix3d toMatrix(const model::Mat3& m) {
  Eigen::Matrix3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}
Eigen::Vector3d toVector(const model::Vec3& v) { return {v[0], v[1], v[2]}; }

void toOdeRotation(const Eigen::Matrix3d& r, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out[4 * i + j] = r(i, j);
    }
    out[4 * i + 3] = 0.0;
  }
}
Eigen::Matrix3d fromOdeRotation(const dReal* r) {
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}
Eigen::Vector3d fromOde(const dReal* v) { return {v[0], v[1], v[2]}; }

// What a geometry is, stored in its user data pointer.
struct GeomTag {
  enum Kind { kGround, kFoot, kLink, kBase } kind = kLink;
  int index = -1;  // foot index for kFoot
};

}  // namespace

struct OdeWorld::Impl {
  WorldSettings settings;
  std::vector<model::BodyDescription> bodies;
  std::vector<model::FrameDescription> frames;
  std::vector<model::CapsuleDescription> capsules;
  std::vector<int> foot_frames;
  int num_joints = 0;
  int num_feet = 0;

  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contact_group = nullptr;
  dThreadingImplementationID threading = nullptr;
  std::vector<dBodyID> ode_bodies;
  std::vector<dJointID> hinges;
  std::vector<dGeomID> geoms;
  std::vector<GeomTag> geom_tags;  // stable storage: reserved before any pointer is taken
  GeomTag ground_tag{GeomTag::kGround, -1};

  // Pre-computed per joint.
  std::vector<double> reflected_inertia;
  std::vector<double> stop_lo, stop_hi;
  std::vector<bool> has_stops;
  std::vector<double> torque_command;
  std::vector<double> applied_torque;

  // Per-body kinematics scratch for setState.
  std::vector<Eigen::Matrix3d> rot;
  std::vector<Eigen::Vector3d> pos, omega, vel;
  std::vector<Eigen::Vector3d> com_local;
  std::vector<Eigen::Matrix3d> joint_rot;
  std::vector<Eigen::Vector3d> joint_trans, axis;

  std::array<BasePush, kMaxPushes> pushes{};
  int num_pushes = 0;

  // Contact arrays, fixed size: no allocation in the collide callback.
  std::array<dContactGeom, kMaxContacts> contact_geoms{};
  std::array<dJointFeedback, kMaxContacts> feedback{};
  std::array<int, kMaxContacts> feedback_foot{};  // foot index or -1
  std::array<bool, kMaxContacts> feedback_robot_is_body1{};
  int num_contacts = 0;
  int num_non_foot_contacts = 0;
  int dropped_contacts = 0;
  std::array<Eigen::Vector3d, kMaxFeet> foot_force{};
  std::array<bool, kMaxFeet> foot_contact{};

  std::int64_t steps = 0;
  Eigen::Vector3d base_acceleration = Eigen::Vector3d::Zero();

  ~Impl() {
    if (contact_group != nullptr) dJointGroupDestroy(contact_group);
    if (space != nullptr) dSpaceDestroy(space);  // destroys the geoms it holds (cleanup mode on)
    if (world != nullptr) dWorldDestroy(world);  // destroys bodies and joints
    if (threading != nullptr) dThreadingFreeImplementation(threading);
  }

  void build(const DescriptionView& d);
  void placeBodies(const double* q, const double* v);
  void collide();
  static void nearCallback(void* data, dGeomID a, dGeomID b);
};

void OdeWorld::Impl::build(const DescriptionView& d) {
  bodies.assign(d.bodies.begin(), d.bodies.end());
  frames.assign(d.frames.begin(), d.frames.end());
  capsules.assign(d.capsules.begin(), d.capsules.end());
  foot_frames.assign(d.foot_frames.begin(), d.foot_frames.end());
  const int nb = static_cast<int>(bodies.size());
  if (nb < 1) throw std::invalid_argument("robot description has no bodies");
  if (bodies[0].parent != -1) throw std::invalid_argument("body 0 must be the floating base (parent -1)");
  num_joints = nb - 1;
  num_feet = static_cast<int>(foot_frames.size());
  if (num_feet > kMaxFeet) throw std::invalid_argument("too many feet for the simulator (kMaxFeet)");
  for (int i = 1; i < nb; ++i) {
    if (bodies[i].parent < 0 || bodies[i].parent >= i) {
      throw std::invalid_argument(std::string("body '") + bodies[i].name +
                                  "': parent must precede it in the table");
    }
    const Eigen::Vector3d a = toVector(bodies[i].axis);
    if (std::abs(a.norm() - 1.0) > 1e-9) {
      throw std::invalid_argument(std::string("body '") + bodies[i].name + "': joint axis is not a unit vector");
    }
  }
  for (int f : foot_frames) {
    if (f < 0 || f >= static_cast<int>(frames.size())) throw std::invalid_argument("foot frame index out of range");
  }
  for (const auto& c : capsules) {
    if (c.body < 0 || c.body >= nb) throw std::invalid_argument("capsule body index out of range");
  }

  rot.assign(nb, Eigen::Matrix3d::Identity());
  pos.assign(nb, Eigen::Vector3d::Zero());
  omega.assign(nb, Eigen::Vector3d::Zero());
  vel.assign(nb, Eigen::Vector3d::Zero());
  com_local.resize(nb);
  joint_rot.resize(nb);
  joint_trans.resize(nb);
  axis.resize(nb);
  for (int i = 0; i < nb; ++i) {
    com_local[i] = toVector(bodies[i].com);
    joint_rot[i] = toMatrix(bodies[i].joint_rotation);
    joint_trans[i] = toVector(bodies[i].joint_translation);
    axis[i] = toVector(bodies[i].axis);
  }

  ensureOdeThreadData();
  world = dWorldCreate();
  dWorldSetGravity(world, settings.gravity.x(), settings.gravity.y(), settings.gravity.z());
  dWorldSetERP(world, settings.world_erp);
  dWorldSetCFM(world, settings.world_cfm);
  dWorldSetAutoDisableFlag(world, 0);  // never put bodies to sleep: it would change the dynamics
  dWorldSetContactSurfaceLayer(world, 0.0);
  threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
  space = dSimpleSpaceCreate(nullptr);
  dSpaceSetCleanup(space, 1);
  contact_group = dJointGroupCreate(0);

  // Bodies at the zero configuration (base at the origin, identity orientation).
  ode_bodies.resize(nb);
  for (int i = 0; i < nb; ++i) {
    const auto& b = bodies[i];
    dBodyID body = dBodyCreate(world);
    dMass m;
    dMassSetZero(&m);
    const Eigen::Matrix3d inertia = toMatrix(b.inertia);
    if (!(b.mass > 0.0)) {
      throw std::invalid_argument(std::string("body '") + b.name + "': mass must be positive for ODE");
    }
    dMassSetParameters(&m, b.mass, 0.0, 0.0, 0.0, inertia(0, 0), inertia(1, 1), inertia(2, 2), inertia(0, 1),
                       inertia(0, 2), inertia(1, 2));
    if (dMassCheck(&m) == 0) {
      throw std::invalid_argument(std::string("body '") + b.name + "': inertia is not physically valid");
    }
    dBodySetMass(body, &m);
    dBodySetGyroscopicMode(body, 1);
    ode_bodies[i] = body;
  }
  // A kinematic body is not moved by forces or joints: a weld to the world without a constraint row to drift.
  if (settings.fixed_base) dBodySetKinematic(ode_bodies[0]);
  // Identity quaternion (x, y, z, w) = (0, 0, 0, 1) at index 6.
  std::vector<double> zero_q(static_cast<std::size_t>(7 + num_joints), 0.0);
  zero_q.at(6) = 1.0;
  std::vector<double> zero_v(static_cast<std::size_t>(6 + num_joints), 0.0);
  placeBodies(zero_q.data(), zero_v.data());

  hinges.resize(num_joints);
  reflected_inertia.assign(num_joints, 0.0);
  stop_lo.assign(num_joints, -dInfinity);
  stop_hi.assign(num_joints, dInfinity);
  has_stops.assign(num_joints, false);
  torque_command.assign(num_joints, 0.0);
  applied_torque.assign(num_joints, 0.0);
  for (int j = 0; j < num_joints; ++j) {
    const int i = j + 1;
    const auto& b = bodies[i];
    dJointID h = dJointCreateHinge(world, nullptr);
    dJointAttach(h, ode_bodies[i], ode_bodies[b.parent]);
    const Eigen::Vector3d anchor = pos[i];
    const Eigen::Vector3d axis_w = rot[i] * axis[i];
    dJointSetHingeAnchor(h, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(h, axis_w.x(), axis_w.y(), axis_w.z());
    if (settings.joint_limits && b.position_upper > b.position_lower) {
      stop_lo[j] = std::max(b.position_lower, -kPi + 1e-6);
      stop_hi[j] = std::min(b.position_upper, kPi - 1e-6);
      has_stops[j] = true;
      dJointSetHingeParam(h, dParamLoStop, stop_lo[j]);
      dJointSetHingeParam(h, dParamHiStop, stop_hi[j]);
      dJointSetHingeParam(h, dParamBounce, 0.0);
      dJointSetHingeParam(h, dParamStopERP, 0.2);
      dJointSetHingeParam(h, dParamStopCFM, 1e-8);
    }
    if (settings.rotor_inertia) {
      reflected_inertia[j] = b.gear_ratio * b.gear_ratio * b.rotor_inertia;
    }
    if (reflected_inertia[j] > 0.0) {
      dJointSetHingeParam(h, dParamCFM, settings.time_step / reflected_inertia[j]);
      dJointSetHingeParam(h, dParamVel, 0.0);
      dJointSetHingeParam(h, dParamFMax, kRotorRowForceBound);
    }
    hinges[j] = h;
  }

  // Geometry. Tags are stored in a vector reserved up front so the pointers given to ODE stay valid.
  const std::size_t max_geoms = capsules.size() + foot_frames.size() + 2;
  geom_tags.reserve(max_geoms);
  auto attach = [&](dGeomID g, int body, const Eigen::Vector3d& p_local, const Eigen::Matrix3d& r_local,
                    GeomTag tag) {
    geom_tags.push_back(tag);
    dGeomSetData(g, &geom_tags.back());
    dGeomSetBody(g, ode_bodies[body]);
    const Eigen::Vector3d offset = p_local - com_local[body];
    dGeomSetOffsetPosition(g, offset.x(), offset.y(), offset.z());
    dMatrix3 r;
    toOdeRotation(r_local, r);
    dGeomSetOffsetRotation(g, r);
    // Robot geometry collides with the ground only (category bit 0 = robot, bit 1 = ground).
    dGeomSetCategoryBits(g, 1u);
    dGeomSetCollideBits(g, 2u);
    geoms.push_back(g);
  };
  for (int f = 0; f < num_feet; ++f) {
    const auto& fr = frames[foot_frames[f]];
    const double radius = std::max(settings.min_foot_radius, d.foot_radius);
    attach(dCreateSphere(space, radius), fr.body, toVector(fr.position), Eigen::Matrix3d::Identity(),
           GeomTag{GeomTag::kFoot, f});
  }
  for (const auto& c : capsules) {
    const Eigen::Vector3d p0 = toVector(c.p0);
    const Eigen::Vector3d p1 = toVector(c.p1);
    const Eigen::Vector3d seg = p1 - p0;
    const double length = seg.norm();
    // ODE's capsule lies along its local z axis, centred on its position.
    const Eigen::Matrix3d r_local =
        length > 1e-12 ? Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), seg / length).toRotationMatrix()
                       : Eigen::Matrix3d::Identity();
    attach(dCreateCapsule(space, c.radius, std::max(length, 1e-9)), c.body, 0.5 * (p0 + p1), r_local,
           GeomTag{GeomTag::kLink, -1});
  }
  if (settings.base_box_size.minCoeff() > 0.0) {
    const auto& s = settings.base_box_size;
    attach(dCreateBox(space, s.x(), s.y(), s.z()), 0, settings.base_box_center, Eigen::Matrix3d::Identity(),
           GeomTag{GeomTag::kBase, -1});
  }
  if (settings.ground) {
    dGeomID plane = dCreatePlane(space, 0.0, 0.0, 1.0, 0.0);
    dGeomSetData(plane, &ground_tag);
    dGeomSetCategoryBits(plane, 2u);
    dGeomSetCollideBits(plane, 1u);
  }
}

// Forward kinematics from (q, v) in the model's convention, then the ODE bodies' CoM poses and velocities.
void OdeWorld::Impl::placeBodies(const double* q, const double* v) {
  const int nb = static_cast<int>(bodies.size());
  Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  quat.normalize();
  rot[0] = quat.toRotationMatrix();
  pos[0] = Eigen::Vector3d(q[0], q[1], q[2]);
  vel[0] = rot[0] * Eigen::Vector3d(v[0], v[1], v[2]);
  omega[0] = rot[0] * Eigen::Vector3d(v[3], v[4], v[5]);
  for (int i = 1; i < nb; ++i) {
    const int p = bodies[i].parent;
    const double qi = q[7 + i - 1];
    const double qdi = v[6 + i - 1];
    rot[i] = rot[p] * joint_rot[i] * Eigen::AngleAxisd(qi, axis[i]).toRotationMatrix();
    pos[i] = pos[p] + rot[p] * joint_trans[i];
    omega[i] = omega[p] + rot[i] * axis[i] * qdi;
    vel[i] = vel[p] + omega[p].cross(pos[i] - pos[p]);
  }
  for (int i = 0; i < nb; ++i) {
    const Eigen::Vector3d c = rot[i] * com_local[i];
    const Eigen::Vector3d pc = pos[i] + c;
    const Eigen::Vector3d vc = vel[i] + omega[i].cross(c);
    dMatrix3 r;
    toOdeRotation(rot[i], r);
    dBodySetPosition(ode_bodies[i], pc.x(), pc.y(), pc.z());
    dBodySetRotation(ode_bodies[i], r);
    dBodySetLinearVel(ode_bodies[i], vc.x(), vc.y(), vc.z());
    dBodySetAngularVel(ode_bodies[i], omega[i].x(), omega[i].y(), omega[i].z());
    dBodySetForce(ode_bodies[i], 0.0, 0.0, 0.0);
    dBodySetTorque(ode_bodies[i], 0.0, 0.0, 0.0);
  }
}

void OdeWorld::Impl::nearCallback(void* data, dGeomID a, dGeomID b) {
  auto* self = static_cast<Impl*>(data);
  const dBodyID ba = dGeomGetBody(a);
  const dBodyID bb = dGeomGetBody(b);
  if (ba != nullptr && bb != nullptr) {
    return;  // robot-robot: no physical self-contact (the detector reports these)
  }
  const int room = kMaxContacts - self->num_contacts;
  const int wanted = self->settings.contact.max_contacts_per_pair;
  const int n = dCollide(a, b, std::min(wanted, room > 0 ? room : 1), &self->contact_geoms[0],
                         sizeof(dContactGeom));
  if (n <= 0) return;
  const double h = self->settings.time_step;
  const auto* tag_a = static_cast<const GeomTag*>(dGeomGetData(a));
  const auto* tag_b = static_cast<const GeomTag*>(dGeomGetData(b));
  const bool robot_is_a = ba != nullptr;
  const GeomTag* robot_tag = robot_is_a ? tag_a : tag_b;
  for (int k = 0; k < n; ++k) {
    if (self->num_contacts >= kMaxContacts) {
      ++self->dropped_contacts;
      continue;
    }
    dContact contact{};
    contact.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    contact.surface.mu = self->settings.contact.friction;
    contact.surface.soft_erp = self->settings.contact.erp(h);
    contact.surface.soft_cfm = self->settings.contact.cfm(h);
    contact.geom = self->contact_geoms[k];
    dJointID j = dJointCreateContact(self->world, self->contact_group, &contact);
    dJointAttach(j, dGeomGetBody(contact.geom.g1), dGeomGetBody(contact.geom.g2));
    const int slot = self->num_contacts++;
    dJointSetFeedback(j, &self->feedback[slot]);
    self->feedback_foot[slot] = (robot_tag != nullptr && robot_tag->kind == GeomTag::kFoot) ? robot_tag->index : -1;
    self->feedback_robot_is_body1[slot] = dGeomGetBody(contact.geom.g1) != nullptr;
    if (self->feedback_foot[slot] < 0) ++self->num_non_foot_contacts;
  }
}

void OdeWorld::Impl::collide() {
  num_contacts = 0;
  num_non_foot_contacts = 0;
  dropped_contacts = 0;
  dSpaceCollide(space, this, &Impl::nearCallback);
}

OdeWorld::OdeWorld(const DescriptionView& description, const WorldSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  if (!(settings.time_step > 0.0)) throw std::invalid_argument("time_step must be positive");
  impl_->settings = settings;
  impl_->build(description);
}

OdeWorld::~OdeWorld() {
  if (impl_) ensureOdeThreadData();  // destruction may happen on another thread than creation
}

int OdeWorld::numBodies() const { return static_cast<int>(impl_->bodies.size()); }
int OdeWorld::numJoints() const { return impl_->num_joints; }
int OdeWorld::numFeet() const { return impl_->num_feet; }
const WorldSettings& OdeWorld::settings() const { return impl_->settings; }

void OdeWorld::setState(const double* q, const double* v) {
  ensureOdeThreadData();
  impl_->placeBodies(q, v);
  impl_->base_acceleration.setZero();
}

void OdeWorld::getState(double* q, double* v) const {
  const Impl& s = *impl_;
  const dBodyID base = s.ode_bodies[0];
  const Eigen::Matrix3d r = fromOdeRotation(dBodyGetRotation(base));
  const dReal* quat = dBodyGetQuaternion(base);  // (w, x, y, z)
  Eigen::Quaterniond qb(quat[0], quat[1], quat[2], quat[3]);
  qb.normalize();
  const Eigen::Vector3d c = r * s.com_local[0];
  const Eigen::Vector3d p = fromOde(dBodyGetPosition(base)) - c;
  const Eigen::Vector3d w = fromOde(dBodyGetAngularVel(base));
  const Eigen::Vector3d vo = fromOde(dBodyGetLinearVel(base)) - w.cross(c);
  const Eigen::Vector3d vb = r.transpose() * vo;
  const Eigen::Vector3d wb = r.transpose() * w;
  q[0] = p.x();
  q[1] = p.y();
  q[2] = p.z();
  q[3] = qb.x();
  q[4] = qb.y();
  q[5] = qb.z();
  q[6] = qb.w();
  for (int k = 0; k < 3; ++k) {
    v[k] = vb[k];
    v[3 + k] = wb[k];
  }
  for (int j = 0; j < s.num_joints; ++j) {
    q[7 + j] = dJointGetHingeAngle(s.hinges[j]);
    v[6 + j] = dJointGetHingeAngleRate(s.hinges[j]);
  }
}

void OdeWorld::setJointTorques(const double* tau) {
  for (int j = 0; j < impl_->num_joints; ++j) impl_->torque_command[j] = tau[j];
}

bool OdeWorld::addBasePush(const BasePush& push) {
  if (impl_->num_pushes >= kMaxPushes) return false;
  impl_->pushes[impl_->num_pushes++] = push;
  return true;
}
void OdeWorld::clearBasePushes() { impl_->num_pushes = 0; }

void OdeWorld::step() {
  ensureOdeThreadData();
  Impl& s = *impl_;
  const double h = s.settings.time_step;
  const double t = static_cast<double>(s.steps) * h;

  for (int j = 0; j < s.num_joints; ++j) {
    const dJointID hinge = s.hinges[j];
    const double qd = dJointGetHingeAngleRate(hinge);
    double tau = s.torque_command[j];
    s.applied_torque[j] = tau;
    if (s.settings.joint_friction) {
      const auto& b = s.bodies[j + 1];
      tau -= b.damping * qd;
      tau -= b.friction * std::clamp(qd / kFrictionVelocityBand, -1.0, 1.0);
    }
    dJointAddHingeTorque(hinge, tau);
    if (s.reflected_inertia[j] > 0.0) {
      const double angle = dJointGetHingeAngle(hinge);
      const bool on_stop = s.has_stops[j] && (angle <= s.stop_lo[j] || angle >= s.stop_hi[j]);
      dJointSetHingeParam(hinge, dParamFMax, on_stop ? 0.0 : kRotorRowForceBound);
      dJointSetHingeParam(hinge, dParamVel, qd);
    }
  }
  const dBodyID base = s.ode_bodies[0];
  for (int k = 0; k < s.num_pushes; ++k) {
    const BasePush& p = s.pushes[k];
    // Half-step tolerance so a push of N steps' duration is applied on exactly N steps.
    if (t >= p.start - 0.5 * h && t < p.start + p.duration - 0.5 * h) {
      dBodyAddForce(base, p.force_world.x(), p.force_world.y(), p.force_world.z());
    }
  }

  // Velocity of the base origin before the step, for the IMU's acceleration.
  const Eigen::Matrix3d r0 = fromOdeRotation(dBodyGetRotation(base));
  const Eigen::Vector3d w0 = fromOde(dBodyGetAngularVel(base));
  const Eigen::Vector3d v0 = fromOde(dBodyGetLinearVel(base)) - w0.cross(r0 * s.com_local[0]);

  s.collide();
  dWorldStep(s.world, h);

  const Eigen::Matrix3d r1 = fromOdeRotation(dBodyGetRotation(base));
  const Eigen::Vector3d w1 = fromOde(dBodyGetAngularVel(base));
  const Eigen::Vector3d v1 = fromOde(dBodyGetLinearVel(base)) - w1.cross(r1 * s.com_local[0]);
  s.base_acceleration = (v1 - v0) / h;

  for (int f = 0; f < s.num_feet; ++f) {
    s.foot_force[f].setZero();
    s.foot_contact[f] = false;
  }
  for (int k = 0; k < s.num_contacts; ++k) {
    const int f = s.feedback_foot[k];
    if (f < 0) continue;
    const dJointFeedback& fb = s.feedback[k];
    s.foot_force[f] += s.feedback_robot_is_body1[k] ? fromOde(fb.f1) : fromOde(fb.f2);
    s.foot_contact[f] = true;
  }
  dJointGroupEmpty(s.contact_group);
  ++s.steps;
}

double OdeWorld::time() const { return static_cast<double>(impl_->steps) * impl_->settings.time_step; }
std::int64_t OdeWorld::stepCount() const { return impl_->steps; }
void OdeWorld::setTime(std::int64_t step_count) { impl_->steps = step_count; }

void OdeWorld::bodyPose(int body, Eigen::Vector3d& origin_world, Eigen::Matrix3d& rotation) const {
  const dBodyID b = impl_->ode_bodies[body];
  rotation = fromOdeRotation(dBodyGetRotation(b));
  origin_world = fromOde(dBodyGetPosition(b)) - rotation * impl_->com_local[body];
}

Eigen::Vector3d OdeWorld::baseAcceleration() const { return impl_->base_acceleration; }
Eigen::Vector3d OdeWorld::footForce(int foot) const { return impl_->foot_force[foot]; }
bool OdeWorld::footInContact(int foot) const { return impl_->foot_contact[foot]; }
int OdeWorld::contactCount() const { return impl_->num_contacts; }
int OdeWorld::nonFootContactCount() const { return impl_->num_non_foot_contacts; }
int OdeWorld::droppedContactCount() const { return impl_->dropped_contacts; }
double OdeWorld::appliedJointTorque(int joint) const { return impl_->applied_torque[joint]; }

}  // namespace rmpwbc::sim
