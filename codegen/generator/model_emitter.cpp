// The generated model: the rigid-body algorithms are traced once over symbolic scalars with every constant of
// the robot known (expression_graph.hpp), and what survives constant folding is emitted as straight-line code.
//
// Formulations (chosen for the operation count, and different from the reference implementation on purpose):
//  - kinematics: world frame, body by body down the tree, with elementary joint rotations;
//  - mass matrix: composite-rigid-body algorithm in body coordinates (inertia as mass, first moment and
//    rotational inertia about the body origin), forces carried to the ancestors one joint at a time;
//  - bias and gravity: recursive Newton-Euler in body coordinates;
//  - Jacobians and Jdot*qdot: world-frame joint axes and classical bias accelerations from the kinematics.
#include "codegen/generator/model_emitter.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <vector>

#include "codegen/generator/expression_graph.hpp"

namespace rmpwbc::codegen {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string str(const std::string& s) { return "\"" + s + "\""; }

std::string vec3(const Eigen::Vector3d& v) { return "{" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "}"; }

std::string mat3(const Eigen::Matrix3d& m) {
  std::string s = "{";
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) s += num(m(i, j)) + (i == 2 && j == 2 ? "" : ", ");
  }
  return s + "}";
}

SVec3 constVec(const Eigen::Vector3d& v) { return svec(v.x(), v.y(), v.z()); }
SMat3 constMat(const Eigen::Matrix3d& m) {
  double r[9];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[3 * i + j] = m(i, j);
  }
  return constantMat(r);
}

// Rotation about a constant unit axis by the angle whose sine and cosine are s and c.
SMat3 axisRotation(const Eigen::Vector3d& a, Sym s, Sym c) {
  int unit = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(a[k]) - 1.0) < 1e-15 && std::abs(a[(k + 1) % 3]) < 1e-15 && std::abs(a[(k + 2) % 3]) < 1e-15) {
      unit = k;
    }
  }
  SMat3 r;
  if (unit >= 0) {
    // Elementary rotation: the axis row/column is a unit vector, the rest is a plane rotation.
    const Sym ss = a[unit] > 0 ? s : -s;
    const int i = (unit + 1) % 3, j = (unit + 2) % 3;
    auto at = [&](int row, int col) -> Sym& { return r[static_cast<std::size_t>(3 * row + col)]; };
    for (auto& e : r) e = sym(0.0);
    at(unit, unit) = sym(1.0);
    at(i, i) = c;
    at(j, j) = c;
    at(i, j) = -ss;
    at(j, i) = ss;
    return r;
  }
  // Rodrigues: c I + s [a]x + (1 - c) a a^T.
  const Sym omc = sym(1.0) - c;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Sym e = (a[i] * a[j]) * omc;
      if (i == j) e = e + c;
      r[static_cast<std::size_t>(3 * i + j)] = e;
    }
  }
  r[1] = r[1] - a.z() * s;
  r[2] = r[2] + a.y() * s;
  r[3] = r[3] + a.z() * s;
  r[5] = r[5] - a.x() * s;
  r[6] = r[6] - a.y() * s;
  r[7] = r[7] + a.x() * s;
  return r;
}

// Spatial inertia in some frame: mass, first moment m*c, rotational inertia about the frame origin.
struct SInertia {
  Sym m;
  SVec3 h;
  SMat3 I;
};


// E I E^T for symmetric I, computing the upper triangle only.
SMat3 rotateSymmetric(const SMat3& E, const SMat3& I) {
  const SMat3 EI = mul(E, I);
  SMat3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      Sym e = sym(0.0);
      for (int k = 0; k < 3; ++k) {
        e = e + EI[static_cast<std::size_t>(3 * i + k)] * E[static_cast<std::size_t>(3 * j + k)];
      }
      r[static_cast<std::size_t>(3 * i + j)] = e;
      r[static_cast<std::size_t>(3 * j + i)] = e;
    }
  }
  return r;
}

// Child-frame inertia expressed in the parent frame; the child frame has rotation E and origin t in the parent.
SInertia toParent(const SInertia& in, const SMat3& E, const Eigen::Vector3d& t) {
  const SVec3 hr = mul(E, in.h);
  SMat3 I = rotateSymmetric(E, in.I);
  const SVec3 tt = constVec(t);
  const Sym th = dot(tt, hr);
  // I' = E I E^T + m (|t|^2 1 - t t^T) + 2 (t.h) 1 - h t^T - t h^T
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
      Sym e = I[3 * ui + uj];
      const double shift = (i == j ? t.squaredNorm() : 0.0) - t[i] * t[j];
      e = e + in.m * sym(shift);
      if (i == j) e = e + sym(2.0) * th;
      e = e - hr[ui] * tt[uj] - tt[ui] * hr[uj];
      I[3 * ui + uj] = e;
      I[3 * uj + ui] = e;
    }
  }
  return SInertia{in.m, hr + in.m * tt, I};
}

using Outputs = std::vector<ExpressionGraph::Output>;

std::string idx(int i) { return std::to_string(i); }

// The tree as the traced algorithms walk it. When the floating base carries L legs of identical structure
// (same local topology, joint axes and joint rotations, frames on the same local bodies), the algorithms walk
// one leg and every leg-local quantity is a vector of L lanes, one per leg (a GCC/Clang vector type in the
// emitted code): the arithmetic of all legs shares instructions, and the emitted code is about L times
// smaller, which keeps the hot path inside the instruction cache. Otherwise L = 1 and the walk covers the tree.
struct TreeView {
  int lanes = 1;
  // Local body k (0 = base) -> global body index per lane.
  std::vector<std::vector<int>> global;
  std::vector<int> parent;  // local parent, -1 for the base
  struct Frame {
    int body = 0;                // local body
    std::vector<int> global;     // global frame index per lane
  };
  std::vector<Frame> frames;     // every frame exactly once (as a lane group or, on the base, a scalar)
  [[nodiscard]] int size() const { return static_cast<int>(parent.size()); }
  [[nodiscard]] bool isBase(int k) const { return k == 0; }
};

bool sameMatrix(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return (a - b).cwiseAbs().maxCoeff() == 0.0; }

TreeView makeView(const RobotTree& t) {
  const int n = static_cast<int>(t.bodies.size());
  // Legs: the subtrees under the base's children, each a contiguous range of bodies (depth-first order).
  std::vector<int> starts;
  for (int b = 1; b < n; ++b) {
    if (t.bodies[static_cast<std::size_t>(b)].parent == 0) starts.push_back(b);
  }
  const int L = static_cast<int>(starts.size());
  bool iso = L >= 2 && (n - 1) % L == 0;
  const int m = iso ? (n - 1) / L : 0;
  for (int l = 0; iso && l < L; ++l) {
    if (starts[static_cast<std::size_t>(l)] != 1 + l * m) iso = false;
  }
  for (int k = 0; iso && k < m; ++k) {
    const TreeBody& ref = t.bodies[static_cast<std::size_t>(1 + k)];
    for (int l = 1; l < L; ++l) {
      const TreeBody& b = t.bodies[static_cast<std::size_t>(1 + l * m + k)];
      const int rp = ref.parent == 0 ? 0 : ref.parent - 1;
      const int bp = b.parent == 0 ? 0 : b.parent - 1 - l * m;
      if (rp != bp || (ref.parent == 0) != (b.parent == 0) || ref.axis != b.axis ||
          !sameMatrix(ref.joint_rotation, b.joint_rotation)) {
        iso = false;
      }
    }
  }
  // Frames per leg, in global order, on corresponding local bodies.
  std::vector<std::vector<int>> leg_frames(static_cast<std::size_t>(std::max(L, 1)));
  std::vector<int> base_frames;
  if (iso) {
    for (std::size_t f = 0; f < t.frames.size(); ++f) {
      const int b = t.frames[f].body;
      if (b == 0) {
        base_frames.push_back(static_cast<int>(f));
      } else {
        leg_frames[static_cast<std::size_t>((b - 1) / m)].push_back(static_cast<int>(f));
      }
    }
    for (int l = 1; l < L && iso; ++l) {
      const auto& a = leg_frames[0];
      const auto& c = leg_frames[static_cast<std::size_t>(l)];
      if (a.size() != c.size()) {
        iso = false;
        break;
      }
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (t.frames[static_cast<std::size_t>(a[i])].body - 1 != t.frames[static_cast<std::size_t>(c[i])].body - 1 - l * m) iso = false;
      }
    }
  }
  TreeView v;
  if (!iso) {
    v.lanes = 1;
    for (int b = 0; b < n; ++b) {
      v.global.push_back({b});
      v.parent.push_back(t.bodies[static_cast<std::size_t>(b)].parent);
    }
    for (std::size_t f = 0; f < t.frames.size(); ++f) v.frames.push_back({t.frames[f].body, {static_cast<int>(f)}});
    return v;
  }
  // Two lanes per group of legs (the width of an SSE2 register; four-lane vectors would be split in two anyway,
  // with their lane extractions going through memory); legs that do not pair up all go into one group.
  const int lanes = L % 2 == 0 ? 2 : L;
  const int groups = L / lanes;
  v.lanes = lanes;
  v.global.push_back(std::vector<int>(static_cast<std::size_t>(lanes), 0));
  v.parent.push_back(-1);
  for (int grp = 0; grp < groups; ++grp) {
    for (int k = 0; k < m; ++k) {
      std::vector<int> gl;
      for (int l = 0; l < lanes; ++l) gl.push_back(1 + (grp * lanes + l) * m + k);
      v.global.push_back(gl);
      const int p = t.bodies[static_cast<std::size_t>(1 + k)].parent;  // leg 0's structure
      v.parent.push_back(p == 0 ? 0 : 1 + grp * m + (p - 1));
    }
  }
  for (int f : base_frames) v.frames.push_back({0, std::vector<int>(static_cast<std::size_t>(lanes), f)});
  for (int grp = 0; grp < groups; ++grp) {
    const auto& first = leg_frames[static_cast<std::size_t>(grp * lanes)];
    for (std::size_t i = 0; i < first.size(); ++i) {
      std::vector<int> gl;
      for (int l = 0; l < lanes; ++l) gl.push_back(leg_frames[static_cast<std::size_t>(grp * lanes + l)][i]);
      const int body_in_leg = t.frames[static_cast<std::size_t>(first[i])].body - 1 - grp * lanes * m;
      v.frames.push_back({1 + grp * m + body_in_leg, gl});
    }
  }
  return v;
}

class Emitter {
 public:
  Emitter(const RobotTree& tree, std::string name) : t_(tree), name_(std::move(name)), v_(makeView(tree)) {}

  std::string run(EmitReport* report);

 private:
  [[nodiscard]] int nb() const { return static_cast<int>(t_.bodies.size()); }
  [[nodiscard]] int nj() const { return nb() - 1; }
  [[nodiscard]] int L() const { return v_.lanes; }
  [[nodiscard]] const TreeBody& body(int b) const { return t_.bodies[static_cast<std::size_t>(b)]; }
  // Global body of local body k in lane l.
  [[nodiscard]] int g(int k, int l) const { return v_.global[static_cast<std::size_t>(k)][static_cast<std::size_t>(l)]; }
  [[nodiscard]] const TreeBody& lbody(int k) const { return body(g(k, 0)); }

  // Per-lane constants and inputs of local body k.
  template <class F>
  Sym lc(int k, F f) const {
    std::vector<double> vals;
    for (int l = 0; l < L(); ++l) vals.push_back(f(body(g(k, l))));
    return laneConstant(vals);
  }
  SVec3 lcVec(int k, Eigen::Vector3d TreeBody::*member) const {
    return {lc(k, [&](const TreeBody& b) { return (b.*member)[0]; }), lc(k, [&](const TreeBody& b) { return (b.*member)[1]; }),
            lc(k, [&](const TreeBody& b) { return (b.*member)[2]; })};
  }
  // text(global index) for every lane.
  template <class F>
  Sym li(int k, F text) const {
    std::vector<std::string> texts;
    for (int l = 0; l < L(); ++l) texts.push_back(text(g(k, l)));
    return laneInput(texts);
  }
  SVec3 liVec(int k, const std::string& field, int offset = 0) const {
    SVec3 r;
    for (int i = 0; i < 3; ++i) {
      r[static_cast<std::size_t>(i)] =
          li(k, [&](int b) { return field + "[" + idx(b + offset) + "](" + idx(i) + ")"; });
    }
    return r;
  }
  SMat3 liRotation(int k) const {
    SMat3 r;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        r[static_cast<std::size_t>(3 * i + j)] =
            li(k, [&](int b) { return "d.body_rotation[" + idx(b) + "](" + idx(i) + ", " + idx(j) + ")"; });
      }
    }
    return r;
  }
  // One destination per lane.
  template <class F>
  std::vector<std::string> dests(int k, F text) const {
    std::vector<std::string> d;
    for (int l = 0; l < L(); ++l) d.push_back(text(g(k, l), l));
    return d;
  }

  SVec3 translation(int k) const { return lcVec(k, &TreeBody::joint_translation); }
  // Joint rotation (child to parent) of local body k, from the stored sines and cosines.
  SMat3 jointRotation(int k) const {
    if (kinematics_variables_) {  // updateKinematics holds them in registers: sk<k>, ck<k>
      return mul(constMat(lbody(k).joint_rotation),
                 axisRotation(lbody(k).axis, laneVariable("sk" + idx(k)), laneVariable("ck" + idx(k))));
    }
    const Sym s = li(k, [](int b) { return "d.sin_[" + idx(b - 1) + "]"; });
    const Sym c = li(k, [](int b) { return "d.cos_[" + idx(b - 1) + "]"; });
    return mul(constMat(lbody(k).joint_rotation), axisRotation(lbody(k).axis, s, c));
  }
  SInertia inertia(int k) const {
    auto io = [](const TreeBody& b, int i, int j) {
      const Eigen::Matrix3d m =
          b.inertia + b.mass * (b.com.squaredNorm() * Eigen::Matrix3d::Identity() - b.com * b.com.transpose());
      return m(i, j);
    };
    SInertia r;
    r.m = lc(k, [](const TreeBody& b) { return b.mass; });
    for (int i = 0; i < 3; ++i) {
      r.h[static_cast<std::size_t>(i)] = lc(k, [&](const TreeBody& b) { return b.mass * b.com[i]; });
      for (int j = 0; j < 3; ++j) r.I[static_cast<std::size_t>(3 * i + j)] = lc(k, [&](const TreeBody& b) { return io(b, i, j); });
    }
    return r;
  }

  std::string function(const std::string& signature, const std::string& pre, const Outputs& outs,
                       const ExpressionGraph& graph, const std::string& key, EmitReport* report) const {
    if (report != nullptr) report->operations[key] = graph.operationCount(outs);
    return "  " + signature + " {\n" + pre + graph.emit(outs, "    ") + "  }\n\n";
  }

  // Writes a lane value of local body k to per-lane destinations, or a base value to one.
  void put(Outputs& out, int k, Sym value, const std::function<std::string(int)>& text) const {
    if (v_.isBase(k)) {
      out.push_back({{text(0)}, value});
    } else {
      out.push_back({dests(k, [&](int b, int) { return text(b); }), value});
    }
  }

  std::string kinematics(EmitReport* report) const;
  std::string massMatrix(EmitReport* report) const;
  std::string rnea(bool gravity, EmitReport* report) const;
  std::string feet(EmitReport* report) const;
  std::string centerOfMass(EmitReport* report) const;
  std::string description() const;

  const RobotTree& t_;
  std::string name_;
  TreeView v_;
  mutable bool kinematics_variables_ = false;
};

std::string Emitter::kinematics(EmitReport* report) const {
  ExpressionGraph graph(L());
  ExpressionGraph::Scope scope(graph);
  kinematics_variables_ = true;
  Outputs out;
  auto q = [](int k) { return input("q[" + idx(k) + "]"); };
  auto vin = [](int k) { return input("v[" + idx(k) + "]"); };
  // Base orientation from the quaternion (x, y, z, w); scaled by 2/|q|^2 so a slightly unnormalised
  // quaternion still gives a rotation matrix (that of the normalised quaternion).
  const Sym x = q(3), y = q(4), z = q(5), w = q(6);
  const Sym k2 = sym(2.0) / (x * x + y * y + z * z + w * w);
  const Sym kx = k2 * x, ky = k2 * y, kz = k2 * z;
  const Sym xx = kx * x, yy = ky * y, zz = kz * z, xy = kx * y, xz = kx * z, yz = ky * z, wx = kx * w, wy = ky * w,
            wz = kz * w;
  const SMat3 R0 = {sym(1.0) - (yy + zz), xy - wz, xz + wy, xy + wz, sym(1.0) - (xx + zz), yz - wx, xz - wy, yz + wx,
                    sym(1.0) - (xx + yy)};
  const int n = v_.size();
  std::vector<SMat3> R(static_cast<std::size_t>(n));
  std::vector<SVec3> p(R.size()), omega(R.size()), vel(R.size()), alpha(R.size()), acc(R.size()), axis(R.size());
  R[0] = R0;
  p[0] = {q(0), q(1), q(2)};
  omega[0] = mul(R0, SVec3{vin(3), vin(4), vin(5)});
  vel[0] = mul(R0, SVec3{vin(0), vin(1), vin(2)});
  alpha[0] = zeroVec();
  acc[0] = cross(omega[0], vel[0]);  // d/dt (R v_lin) with vdot = 0
  for (int k = 1; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const auto up = static_cast<std::size_t>(v_.parent[uk]);
    const SMat3 Rp = R[up];
    R[uk] = mul(Rp, jointRotation(k));
    const SVec3 r = mul(Rp, translation(k));
    p[uk] = p[up] + r;
    // The axis is fixed in both the parent and the child: world axis = R_parent E0 a.
    axis[uk] = mul(mul(Rp, constMat(lbody(k).joint_rotation)), constVec(lbody(k).axis));
    const Sym qd = li(k, [](int b) { return "v[" + idx(5 + b) + "]"; });
    const SVec3 wq = qd * axis[uk];
    omega[uk] = omega[up] + wq;
    vel[uk] = vel[up] + cross(omega[up], r);
    alpha[uk] = alpha[up] + cross(omega[up], wq);
    acc[uk] = acc[up] + cross(alpha[up], r) + cross(omega[up], cross(omega[up], r));
  }
  for (int k = 0; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    for (int i = 0; i < 3; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const std::string I = idx(i);
      for (int j = 0; j < 3; ++j) {
        put(out, k, R[uk][3 * ui + static_cast<std::size_t>(j)],
            [&](int b) { return "d.body_rotation[" + idx(b) + "](" + I + ", " + idx(j) + ")"; });
      }
      put(out, k, p[uk][ui], [&](int b) { return "d.body_position[" + idx(b) + "](" + I + ")"; });
      put(out, k, omega[uk][ui], [&](int b) { return "d.body_angular_velocity[" + idx(b) + "](" + I + ")"; });
      put(out, k, vel[uk][ui], [&](int b) { return "d.body_linear_velocity[" + idx(b) + "](" + I + ")"; });
      put(out, k, alpha[uk][ui], [&](int b) { return "d.body_angular_acceleration_bias_[" + idx(b) + "](" + I + ")"; });
      put(out, k, acc[uk][ui], [&](int b) { return "d.body_linear_acceleration_bias_[" + idx(b) + "](" + I + ")"; });
      if (k > 0) put(out, k, axis[uk][ui], [&](int b) { return "d.joint_axis_[" + idx(b - 1) + "](" + I + ")"; });
    }
  }
  for (const auto& fr : v_.frames) {
    const auto ub = static_cast<std::size_t>(fr.body);
    SVec3 pos;
    for (int i = 0; i < 3; ++i) {
      std::vector<double> vals;
      for (int f : fr.global) vals.push_back(t_.frames[static_cast<std::size_t>(f)].position[i]);
      pos[static_cast<std::size_t>(i)] = laneConstant(vals);
    }
    const SVec3 pf = p[ub] + mul(R[ub], pos);
    for (int i = 0; i < 3; ++i) {
      std::vector<std::string> d;
      for (int f : fr.global) d.push_back("d.frame_position[" + idx(f) + "](" + idx(i) + ")");
      if (fr.body == 0) d.resize(1);
      out.push_back({d, pf[static_cast<std::size_t>(i)]});
    }
  }
  kinematics_variables_ = false;
  // Sines and cosines of the joint angles, all legs' joints at once in the lanes.
  std::string pre = "    d.q = q;\n    d.v = v;\n";
  for (int k = 1; k < n; ++k) {
    const std::string K = idx(k);
    if (L() == 1) {
      pre += "    double sk" + K + " = 0.0, ck" + K + " = 0.0;\n    model::fastSinCos(q[" + idx(6 + g(k, 0)) + "], sk" + K +
             ", ck" + K + ");\n";
    } else {
      pre += "    Lanes sk" + K + ", ck" + K + ";\n    model::fastSinCosLanes<" + idx(L()) + ">(Lanes{";
      for (int l = 0; l < L(); ++l) pre += (l ? ", " : "") + std::string("q[") + idx(6 + g(k, l)) + "]";
      pre += "}, sk" + K + ", ck" + K + ");\n";
    }
    for (int l = 0; l < L(); ++l) {
      const std::string lane = L() == 1 ? "" : "[" + idx(l) + "]";
      pre += "    d.sin_[" + idx(g(k, l) - 1) + "] = sk" + K + lane + ";\n    d.cos_[" + idx(g(k, l) - 1) + "] = ck" + K +
             lane + ";\n";
    }
  }
  return function("static void updateKinematics(Data& d, const ConfigVector& q, const TangentVector& v)", pre, out,
                  graph, "updateKinematics", report);
}

// Symmetric output matrix (mass matrix, Jacobians) filled entry by entry; unset entries are written as zeros.
class OutputMatrix {
 public:
  OutputMatrix(int rows, int cols, std::function<std::string(int, int)> name)
      : rows_(rows), cols_(cols), name_(std::move(name)), set_(static_cast<std::size_t>(rows * cols), 0) {}
  // Lane value: entry (rows[l], cols[l]) of lane l.
  void set(const std::vector<int>& r, const std::vector<int>& c, Sym value, bool symmetric, Outputs& out) {
    std::vector<std::string> d, dt;
    for (std::size_t l = 0; l < r.size(); ++l) {
      mark(r[l], c[l]);
      d.push_back(name_(r[l], c[l]));
      if (symmetric && r[l] != c[l]) {
        mark(c[l], r[l]);
        dt.push_back(name_(c[l], r[l]));
      }
    }
    out.push_back({d, value});
    if (!dt.empty()) out.push_back({dt, value});
  }
  void zeros(Outputs& out) {
    for (int i = 0; i < rows_; ++i) {
      for (int j = 0; j < cols_; ++j) {
        if (!set_[static_cast<std::size_t>(i * cols_ + j)]) out.push_back({{name_(i, j)}, sym(0.0)});
      }
    }
  }

 private:
  void mark(int i, int j) { set_[static_cast<std::size_t>(i * cols_ + j)] = 1; }
  int rows_, cols_;
  std::function<std::string(int, int)> name_;
  std::vector<char> set_;
};

std::string Emitter::massMatrix(EmitReport* report) const {
  ExpressionGraph graph(L());
  ExpressionGraph::Scope scope(graph);
  const int n = v_.size();
  std::vector<SMat3> E(static_cast<std::size_t>(n));
  std::vector<SInertia> Ic;
  for (int k = 0; k < n; ++k) Ic.push_back(inertia(k));
  for (int k = 1; k < n; ++k) E[static_cast<std::size_t>(k)] = jointRotation(k);
  // Composite inertias, leaves first (parents always precede children). Legs meet at the base: lane sums.
  for (int k = n - 1; k > 0; --k) {
    const auto uk = static_cast<std::size_t>(k);
    SInertia c = toParent(Ic[uk], E[uk], lbody(k).joint_translation);
    if (L() > 1) {
      // toParent took the translation of lane 0; redo it per lane when the lanes' translations differ.
      const SVec3 tt = translation(k);
      const SVec3 hr = mul(E[uk], Ic[uk].h);
      SMat3 I = rotateSymmetric(E[uk], Ic[uk].I);
      const Sym th = dot(tt, hr);
      for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
          const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
          const Sym shift = (i == j ? dot(tt, tt) : sym(0.0)) - tt[ui] * tt[uj];
          Sym e = I[3 * ui + uj] + Ic[uk].m * shift;
          if (i == j) e = e + sym(2.0) * th;
          e = e - hr[ui] * tt[uj] - tt[ui] * hr[uj];
          I[3 * ui + uj] = e;
          I[3 * uj + ui] = e;
        }
      }
      c = SInertia{Ic[uk].m, hr + Ic[uk].m * tt, I};
    }
    const int pk = v_.parent[uk];
    SInertia& p = Ic[static_cast<std::size_t>(pk)];
    if (pk == 0) {
      p.m = p.m + laneSum(c.m);
      for (std::size_t i = 0; i < 3; ++i) p.h[i] = p.h[i] + laneSum(c.h[i]);
      for (std::size_t i = 0; i < 9; ++i) p.I[i] = p.I[i] + laneSum(c.I[i]);
    } else {
      p.m = p.m + c.m;
      p.h = p.h + c.h;
      p.I = add(p.I, c.I);
    }
  }
  const int nv = 6 + nj();
  Outputs out;
  OutputMatrix M(nv, nv, [](int r, int c) { return "d.mass_matrix(" + idx(r) + ", " + idx(c) + ")"; });
  auto base = [&](int r, int c, Sym e) { M.set({r}, {c}, e, r != c, out); };
  {
    const SInertia& c = Ic[0];
    for (int i = 0; i < 3; ++i) base(i, i, c.m);
    const SVec3& h = c.h;
    // Linear rows: m v - h x w; angular rows: I w + h x v.
    base(0, 4, h[2]);
    base(0, 5, -h[1]);
    base(1, 3, -h[2]);
    base(1, 5, h[0]);
    base(2, 3, h[1]);
    base(2, 4, -h[0]);
    for (int i = 0; i < 3; ++i) {
      for (int j = i; j < 3; ++j) base(3 + i, 3 + j, c.I[static_cast<std::size_t>(3 * i + j)]);
    }
  }
  auto cols = [&](int k, int offset) {
    std::vector<int> r;
    for (int l = 0; l < L(); ++l) r.push_back(offset + g(k, l));
    return r;
  };
  auto same = [&](int value) { return std::vector<int>(static_cast<std::size_t>(L()), value); };
  for (int k = 1; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const std::vector<int> col = cols(k, 5);
    const SVec3 a = constVec(lbody(k).axis);
    SVec3 nmom = mul(Ic[uk].I, a);   // angular part of the force I_c S
    SVec3 flin = cross(a, Ic[uk].h);  // linear part
    const Sym rotor = lc(k, [](const TreeBody& b) { return b.gear_ratio * b.gear_ratio * b.rotor_inertia; });
    M.set(col, col, dot(a, nmom) + rotor, false, out);
    for (int j = k; j > 0; j = v_.parent[static_cast<std::size_t>(j)]) {
      const auto uj = static_cast<std::size_t>(j);
      flin = mul(E[uj], flin);
      nmom = mul(E[uj], nmom) + cross(translation(j), flin);
      const int parent = v_.parent[uj];
      if (parent > 0) M.set(cols(parent, 5), col, dot(constVec(lbody(parent).axis), nmom), true, out);
    }
    for (int i = 0; i < 3; ++i) {
      M.set(same(i), col, flin[static_cast<std::size_t>(i)], true, out);
      M.set(same(3 + i), col, nmom[static_cast<std::size_t>(i)], true, out);
    }
  }
  M.zeros(out);
  return function("static void computeMassMatrix(Data& d)", "", out, graph, "computeMassMatrix", report);
}

std::string Emitter::rnea(bool gravity, EmitReport* report) const {
  ExpressionGraph graph(L());
  ExpressionGraph::Scope scope(graph);
  const int n = v_.size();
  auto vin = [](int k) { return input("d.v[" + idx(k) + "]"); };
  std::vector<SVec3> w(static_cast<std::size_t>(n)), lin(w.size()), al(w.size()), ac(w.size()), fa(w.size()),
      fl(w.size());
  std::vector<SMat3> E(w.size());
  if (gravity) {
    w[0] = lin[0] = al[0] = zeroVec();
    // The base accelerates upwards at g: R^T (0, 0, g) in base coordinates.
    ac[0] = {sym(9.81) * input("d.body_rotation[0](2, 0)"), sym(9.81) * input("d.body_rotation[0](2, 1)"),
             sym(9.81) * input("d.body_rotation[0](2, 2)")};
  } else {
    lin[0] = {vin(0), vin(1), vin(2)};
    w[0] = {vin(3), vin(4), vin(5)};
    al[0] = ac[0] = zeroVec();
  }
  for (int k = 1; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k), up = static_cast<std::size_t>(v_.parent[uk]);
    E[uk] = jointRotation(k);
    const SVec3 tt = translation(k);
    const SVec3 a = constVec(lbody(k).axis);
    const SVec3 wp = mulT(E[uk], w[up]);
    const SVec3 sq = gravity ? zeroVec() : li(k, [](int b) { return "d.v[" + idx(5 + b) + "]"; }) * a;
    w[uk] = wp + sq;
    lin[uk] = mulT(E[uk], lin[up] + cross(w[up], tt));
    al[uk] = mulT(E[uk], al[up]) + cross(wp, sq);
    ac[uk] = mulT(E[uk], ac[up] + cross(al[up], tt)) + cross(lin[uk], sq);
  }
  for (int k = 0; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const SInertia I = inertia(k);
    const SVec3 hw = mul(I.I, w[uk]) + cross(I.h, lin[uk]);  // angular momentum about the body origin
    const SVec3 hv = I.m * lin[uk] + cross(w[uk], I.h);      // linear momentum
    fa[uk] = mul(I.I, al[uk]) + cross(I.h, ac[uk]) + cross(w[uk], hw) + cross(lin[uk], hv);
    fl[uk] = I.m * ac[uk] + cross(al[uk], I.h) + cross(w[uk], hv);
  }
  const std::string target = gravity ? "d.gravity" : "d.bias";
  Outputs out;
  for (int k = n - 1; k > 0; --k) {
    const auto uk = static_cast<std::size_t>(k), up = static_cast<std::size_t>(v_.parent[uk]);
    put(out, k, dot(constVec(lbody(k).axis), fa[uk]), [&](int b) { return target + "[" + idx(5 + b) + "]"; });
    const SVec3 f = mul(E[uk], fl[uk]);
    const SVec3 m = mul(E[uk], fa[uk]) + cross(translation(k), f);
    if (up == 0) {
      for (std::size_t i = 0; i < 3; ++i) {
        fl[0][i] = fl[0][i] + laneSum(f[i]);
        fa[0][i] = fa[0][i] + laneSum(m[i]);
      }
    } else {
      fl[up] = fl[up] + f;
      fa[up] = fa[up] + m;
    }
  }
  for (int i = 0; i < 3; ++i) {
    out.push_back({{target + "[" + idx(i) + "]"}, fl[0][static_cast<std::size_t>(i)]});
    out.push_back({{target + "[" + idx(3 + i) + "]"}, fa[0][static_cast<std::size_t>(i)]});
  }
  return gravity ? function("static void computeGravity(Data& d)", "", out, graph, "computeGravity", report)
                 : function("static void computeBias(Data& d)", "", out, graph, "computeBias", report);
}

SVec3 dataVec(const std::string& field, int index) {
  return {input(field + "[" + idx(index) + "](0)"), input(field + "[" + idx(index) + "](1)"),
          input(field + "[" + idx(index) + "](2)")};
}
SMat3 dataRotation(int b) {
  SMat3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r[static_cast<std::size_t>(3 * i + j)] = input("d.body_rotation[" + idx(b) + "](" + idx(i) + ", " + idx(j) + ")");
    }
  }
  return r;
}

std::string Emitter::feet(EmitReport* report) const {
  ExpressionGraph graph(L());
  ExpressionGraph::Scope scope(graph);
  Outputs out;
  const SMat3 R0 = dataRotation(0);
  const SVec3 p0 = dataVec("d.body_position", 0);
  std::string pre;
  for (std::size_t k = 0; k < t_.foot_frames.size(); ++k) {
    pre += "    d.foot_position[" + std::to_string(k) + "] = d.frame_position[" + idx(t_.foot_frames[k]) + "];\n";
  }
  auto footIndex = [&](int frame) {
    for (std::size_t k = 0; k < t_.foot_frames.size(); ++k) {
      if (t_.foot_frames[k] == frame) return static_cast<int>(k);
    }
    return -1;
  };
  for (const auto& fr : v_.frames) {
    if (footIndex(fr.global[0]) < 0) continue;
    const int lanes = fr.body == 0 ? 1 : L();
    std::vector<int> foot;
    for (int l = 0; l < lanes; ++l) foot.push_back(footIndex(fr.global[static_cast<std::size_t>(l)]));
    // Frame positions of the lanes' feet.
    auto frameInput = [&](int i) {
      std::vector<std::string> texts;
      for (int l = 0; l < L(); ++l) {
        texts.push_back("d.frame_position[" + idx(fr.global[static_cast<std::size_t>(lanes == 1 ? 0 : l)]) + "](" + idx(i) + ")");
      }
      return laneInput(texts);
    };
    const SVec3 p = {frameInput(0), frameInput(1), frameInput(2)};
    std::vector<OutputMatrix> J;
    for (int l = 0; l < lanes; ++l) {
      const std::string K = std::to_string(foot[static_cast<std::size_t>(l)]);
      J.emplace_back(3, 6 + nj(), [K](int r, int c) { return "d.foot_jacobian[" + K + "](" + idx(r) + ", " + idx(c) + ")"; });
    }
    auto set = [&](int r, const std::vector<int>& c, Sym value) {
      if (lanes == 1) {
        J[0].set({r}, {c[0]}, value, false, out);
        return;
      }
      // One output per lane group: register the entries in each lane's matrix, emit once.
      std::vector<std::string> d;
      for (int l = 0; l < lanes; ++l) {
        Outputs scratch;
        J[static_cast<std::size_t>(l)].set({r}, {c[static_cast<std::size_t>(l)]}, value, false, scratch);
        d.push_back(scratch[0].dests[0]);
      }
      out.push_back({d, value});
    };
    const SVec3 r0 = p - p0;
    for (int c = 0; c < 3; ++c) {
      const SVec3 ang = cross(column(R0, c), r0);
      for (int r = 0; r < 3; ++r) {
        set(r, std::vector<int>(static_cast<std::size_t>(lanes), c), R0[static_cast<std::size_t>(3 * r + c)]);
        set(r, std::vector<int>(static_cast<std::size_t>(lanes), 3 + c), ang[static_cast<std::size_t>(r)]);
      }
    }
    for (int k = fr.body; k > 0; k = v_.parent[static_cast<std::size_t>(k)]) {
      const SVec3 col = cross(liVec(k, "d.joint_axis_", -1), p - liVec(k, "d.body_position"));
      std::vector<int> c;
      for (int l = 0; l < lanes; ++l) c.push_back(5 + g(k, l));
      for (int r = 0; r < 3; ++r) set(r, c, col[static_cast<std::size_t>(r)]);
    }
    for (auto& m : J) m.zeros(out);
    const SVec3 rb = p - liVec(fr.body, "d.body_position");
    const SVec3 wb = liVec(fr.body, "d.body_angular_velocity");
    const SVec3 a = liVec(fr.body, "d.body_linear_acceleration_bias_") +
                    cross(liVec(fr.body, "d.body_angular_acceleration_bias_"), rb) + cross(wb, cross(wb, rb));
    for (int r = 0; r < 3; ++r) {
      std::vector<std::string> d;
      for (int l = 0; l < lanes; ++l) d.push_back("d.foot_jdot_qdot[" + idx(foot[static_cast<std::size_t>(l)]) + "](" + idx(r) + ")");
      out.push_back({d, a[static_cast<std::size_t>(r)]});
    }
  }
  return function("static void computeFootKinematics(Data& d)", pre, out, graph, "computeFootKinematics", report);
}

std::string Emitter::centerOfMass(EmitReport* report) const {
  ExpressionGraph graph(L());
  ExpressionGraph::Scope scope(graph);
  const int n = v_.size();
  std::vector<SVec3> sub(static_cast<std::size_t>(n));
  std::vector<Sym> msub(sub.size());
  SVec3 total = zeroVec(), total_dot = zeroVec();
  std::vector<SVec3> leg_total(sub.size(), zeroVec()), leg_total_dot(sub.size(), zeroVec());
  for (int k = 0; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const Sym m = lc(k, [](const TreeBody& b) { return b.mass; });
    const SVec3 rc = mul(liRotation(k), lcVec(k, &TreeBody::com));
    const SVec3 c = liVec(k, "d.body_position") + rc;
    const SVec3 cdot = liVec(k, "d.body_linear_velocity") + cross(liVec(k, "d.body_angular_velocity"), rc);
    sub[uk] = m * c;
    msub[uk] = m;
    if (k == 0) {
      total = total + sub[uk];
      total_dot = total_dot + m * cdot;
    } else {
      const SVec3 mc = m * cdot;
      for (std::size_t i = 0; i < 3; ++i) {
        total[i] = total[i] + laneSum(sub[uk][i]);
        total_dot[i] = total_dot[i] + laneSum(mc[i]);
      }
    }
  }
  for (int k = n - 1; k > 0; --k) {  // subtree first moments within the legs
    const auto uk = static_cast<std::size_t>(k), up = static_cast<std::size_t>(v_.parent[uk]);
    if (up == 0) continue;
    sub[up] = sub[up] + sub[uk];
    msub[up] = msub[up] + msub[uk];
  }
  const Sym inv = sym(1.0 / t_.total_mass);
  const SVec3 com = inv * total;
  Outputs out;
  for (int i = 0; i < 3; ++i) {
    out.push_back({{"d.com_position(" + idx(i) + ")"}, com[static_cast<std::size_t>(i)]});
    out.push_back({{"d.com_velocity(" + idx(i) + ")"}, inv * total_dot[static_cast<std::size_t>(i)]});
  }
  OutputMatrix J(3, 6 + nj(), [](int r, int c) { return "d.com_jacobian(" + idx(r) + ", " + idx(c) + ")"; });
  const SMat3 R0 = dataRotation(0);
  const SVec3 r0 = com - dataVec("d.body_position", 0);
  for (int k = 0; k < 3; ++k) {
    const SVec3 ang = cross(column(R0, k), r0);
    for (int r = 0; r < 3; ++r) {
      J.set({r}, {k}, R0[static_cast<std::size_t>(3 * r + k)], false, out);
      J.set({r}, {3 + k}, ang[static_cast<std::size_t>(r)], false, out);
    }
  }
  for (int k = 1; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const SVec3 col = inv * cross(liVec(k, "d.joint_axis_", -1), sub[uk] - msub[uk] * liVec(k, "d.body_position"));
    std::vector<int> c;
    for (int l = 0; l < L(); ++l) c.push_back(5 + g(k, l));
    for (int r = 0; r < 3; ++r) J.set(std::vector<int>(static_cast<std::size_t>(L()), r), c, col[static_cast<std::size_t>(r)], false, out);
  }
  J.zeros(out);
  return function("static void computeCenterOfMass(Data& d)", "", out, graph, "computeCenterOfMass", report);
}

std::string Emitter::description() const {
  std::ostringstream s;
  s << "  static constexpr DescriptionType kDescription{\n      " << str(t_.name) << ",\n      {{\n";
  for (const TreeBody& b : t_.bodies) {
    s << "          model::BodyDescription{" << str(b.name) << ", " << b.parent << ", " << str(b.joint_name) << ", "
      << vec3(b.joint_translation) << ",\n                                 " << mat3(b.joint_rotation) << ", "
      << vec3(b.axis) << ", " << num(b.position_lower) << ", " << num(b.position_upper) << ", "
      << num(b.velocity_limit) << ", " << num(b.effort_limit) << ", " << num(b.damping) << ", " << num(b.friction)
      << ",\n                                 " << num(b.mass) << ", " << vec3(b.com) << ", " << mat3(b.inertia)
      << ",\n                                 " << num(b.parent < 0 ? 0.0 : b.gear_ratio) << ", "
      << num(b.parent < 0 ? 0.0 : b.actuator_ratio) << ", " << num(b.rotor_inertia) << ", " << str(b.actuator)
      << "},\n";
  }
  s << "      }},\n      {{\n";
  for (const TreeFrame& f : t_.frames) {
    s << "          model::FrameDescription{" << str(f.name) << ", " << f.body << ", " << vec3(f.position) << "},\n";
  }
  s << "      }},\n      {{\n";
  for (const TreeCapsule& c : t_.capsules) {
    s << "          model::CapsuleDescription{" << str(c.name) << ", " << c.body << ", " << vec3(c.p0) << ", "
      << vec3(c.p1) << ", " << num(c.radius) << "},\n";
  }
  s << "      }},\n      {{";
  for (std::size_t k = 0; k < t_.foot_frames.size(); ++k) s << (k ? ", " : "") << t_.foot_frames[k];
  s << "}},\n      " << num(t_.foot_radius) << ",\n      " << num(t_.total_mass) << "};\n\n";
  return s.str();
}

template <class T, class F>
std::string list(const std::vector<T>& v, F f) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + f(v[k]);
  return s;
}

std::string Emitter::run(EmitReport* report) {
  const int n = nb();
  std::ostringstream s;
  s << "// Generated by rmpwbc-codegen from " << t_.source << ". Do not edit: edit the URDF instead.\n"
    << "// Interface and conventions: docs/model-api.md.\n"
    << "#pragma once\n\n#include <Eigen/Core>\n#include <array>\n#include <cmath>\n#include <cstddef>\n\n"
    << "#include \"firmware/model/fast_sincos.hpp\"\n#include \"firmware/model/floating_base.hpp\"\n#include \"firmware/model/robot_description.hpp\"\n\n"
    << "namespace rmpwbc::robots {\n\n"
    << "struct " << name_ << " {\n"
    << "  static constexpr int kNumJoints = " << nj() << ";\n"
    << "  static constexpr int kNq = 7 + kNumJoints;\n"
    << "  static constexpr int kNv = 6 + kNumJoints;\n"
    << "  static constexpr int kNumBodies = " << n << ";\n"
    << "  static constexpr int kNumFrames = " << t_.frames.size() << ";\n"
    << "  static constexpr int kNumFeet = " << t_.foot_frames.size() << ";\n"
    << "  static constexpr int kNumCapsules = " << t_.capsules.size() << ";\n"
    << "  static constexpr double kTotalMass = " << num(t_.total_mass) << ";\n"
    << "  static constexpr double kGravity = 9.81;\n";
  std::vector<int> foot_bodies;
  for (int f : t_.foot_frames) foot_bodies.push_back(t_.frames[static_cast<std::size_t>(f)].body);
  auto ints = [](int x) { return std::to_string(x); };
  s << "  static constexpr std::array<int, kNumFeet> kFootFrames{{" << list(t_.foot_frames, ints) << "}};\n"
    << "  static constexpr std::array<int, kNumFeet> kFootBodies{{" << list(foot_bodies, ints) << "}};\n";
  std::vector<int> parents;
  for (const auto& b : t_.bodies) parents.push_back(b.parent);
  s << "  // Parent body of each body (-1 for the floating base); joint j moves body j + 1.\n"
    << "  static constexpr std::array<int, kNumBodies> kParents{{" << list(parents, ints) << "}};\n";
  std::vector<double> reflected;
  for (int b = 1; b < n; ++b) reflected.push_back(body(b).gear_ratio * body(b).gear_ratio * body(b).rotor_inertia);
  s << "  // gear_ratio^2 * rotor_inertia, added to the joint's diagonal entry of the mass matrix.\n"
    << "  static constexpr std::array<double, kNumJoints> kReflectedRotorInertia{{" << list(reflected, num) << "}};\n";
  s << "  // kSupport[body][joint]: the joint lies between the base and the body.\n"
    << "  static constexpr std::array<std::array<bool, kNumJoints>, kNumBodies> kSupport{{\n";
  for (int b = 0; b < n; ++b) {
    s << "      {{";
    for (int j = 0; j < nj(); ++j) s << (j ? ", " : "") << (t_.supports(b, j) ? "true" : "false");
    s << "}},\n";
  }
  s << "  }};\n\n"
    << "  using DescriptionType = model::RobotDescription<" << n << ", " << t_.frames.size() << ", "
    << t_.capsules.size() << ", " << t_.foot_frames.size() << ">;\n"
    << description();
  if (v_.lanes > 1) {
    s << "  // The legs' arithmetic runs in SIMD lanes, one per leg (GCC/Clang vector extension).\n"
      << "  using Lanes = model::LaneTypes<" << v_.lanes << ">::Real;\n\n";
  }
  s << R"(  using ConfigVector = Eigen::Matrix<double, kNq, 1>;
  using TangentVector = Eigen::Matrix<double, kNv, 1>;
  using JointVector = Eigen::Matrix<double, kNumJoints, 1>;
  using MassMatrix = Eigen::Matrix<double, kNv, kNv>;
  using PointJacobian = Eigen::Matrix<double, 3, kNv>;
  using BodyJacobian = Eigen::Matrix<double, 6, kNv>;

  struct Data {
    ConfigVector q;
    TangentVector v;
    std::array<Eigen::Matrix3d, kNumBodies> body_rotation;          // body to world
    std::array<Eigen::Vector3d, kNumBodies> body_position;          // body origin in world
    std::array<Eigen::Vector3d, kNumBodies> body_angular_velocity;  // world frame
    std::array<Eigen::Vector3d, kNumBodies> body_linear_velocity;   // of the body origin, world frame
    std::array<Eigen::Vector3d, kNumFrames> frame_position;         // world
    std::array<Eigen::Vector3d, kNumFeet> foot_position;            // world
    std::array<PointJacobian, kNumFeet> foot_jacobian;
    std::array<Eigen::Vector3d, kNumFeet> foot_jdot_qdot;
    MassMatrix mass_matrix;
    TangentVector bias;
    TangentVector gravity;
    Eigen::Vector3d com_position;
    Eigen::Vector3d com_velocity;
    PointJacobian com_jacobian;
    // Scratch written by updateKinematics.
    std::array<double, kNumJoints> sin_;
    std::array<double, kNumJoints> cos_;
    std::array<Eigen::Vector3d, kNumJoints> joint_axis_;                      // world frame
    std::array<Eigen::Vector3d, kNumBodies> body_angular_acceleration_bias_;  // world, when vdot = 0
    std::array<Eigen::Vector3d, kNumBodies> body_linear_acceleration_bias_;   // of the origin, world, vdot = 0
  };

)";
  s << kinematics(report) << massMatrix(report) << rnea(false, report) << rnea(true, report) << feet(report)
    << centerOfMass(report);
  s << R"(  // A point fixed to `body`, given by its world position. An out-of-range body gives a zero Jacobian.
  static void pointJacobian(const Data& d, int body, const Eigen::Vector3d& point_world, PointJacobian& J) {
    if (body < 0 || body >= kNumBodies) {
      J.setZero();
      return;
    }
    const Eigen::Matrix3d& R = d.body_rotation[0];
    const Eigen::Vector3d r0 = point_world - d.body_position[0];
    J.template leftCols<3>() = R;
    for (int k = 0; k < 3; ++k) J.col(3 + k) = R.col(k).cross(r0);
    const auto& support = kSupport[static_cast<std::size_t>(body)];
    for (int j = 0; j < kNumJoints; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      if (support[uj]) {
        J.col(6 + j) = d.joint_axis_[uj].cross(point_world - d.body_position[uj + 1]);
      } else {
        J.col(6 + j).setZero();
      }
    }
  }

  static void pointJdotQdot(const Data& d, int body, const Eigen::Vector3d& point_world, Eigen::Vector3d& a) {
    if (body < 0 || body >= kNumBodies) {
      a.setZero();
      return;
    }
    const auto ub = static_cast<std::size_t>(body);
    const Eigen::Vector3d r = point_world - d.body_position[ub];
    const Eigen::Vector3d& w = d.body_angular_velocity[ub];
    a = d.body_linear_acceleration_bias_[ub] + d.body_angular_acceleration_bias_[ub].cross(r) + w.cross(w.cross(r));
  }

  // World-aligned at the body origin, rows [angular; linear].
  static void bodyJacobian(const Data& d, int body, BodyJacobian& J) {
    if (body < 0 || body >= kNumBodies) {
      J.setZero();
      return;
    }
    const auto ub = static_cast<std::size_t>(body);
    const Eigen::Matrix3d& R = d.body_rotation[0];
    const Eigen::Vector3d& p = d.body_position[ub];
    const Eigen::Vector3d r0 = p - d.body_position[0];
    J.template block<3, 3>(0, 0).setZero();
    J.template block<3, 3>(3, 0) = R;
    J.template block<3, 3>(0, 3) = R;
    for (int k = 0; k < 3; ++k) J.template block<3, 1>(3, 3 + k) = R.col(k).cross(r0);
    const auto& support = kSupport[ub];
    for (int j = 0; j < kNumJoints; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      if (support[uj]) {
        J.template block<3, 1>(0, 6 + j) = d.joint_axis_[uj];
        J.template block<3, 1>(3, 6 + j) = d.joint_axis_[uj].cross(p - d.body_position[uj + 1]);
      } else {
        J.col(6 + j).setZero();
      }
    }
  }

  static void bodyJdotQdot(const Data& d, int body, Eigen::Matrix<double, 6, 1>& a) {
    if (body < 0 || body >= kNumBodies) {
      a.setZero();
      return;
    }
    const auto ub = static_cast<std::size_t>(body);
    a.template head<3>() = d.body_angular_acceleration_bias_[ub];
    a.template tail<3>() = d.body_linear_acceleration_bias_[ub];
  }

  static void integrate(const ConfigVector& q, const TangentVector& v, double dt, ConfigVector& q_out) {
    model::integrateFloatingBase(q, v, dt, q_out);
  }

  static void difference(const ConfigVector& q0, const ConfigVector& q1, TangentVector& v_out) {
    model::differenceFloatingBase(q0, q1, v_out);
  }
};

}  // namespace rmpwbc::robots
)";
  return s.str();
}

}  // namespace

std::string emitModelHeader(const RobotTree& tree, const std::string& struct_name, EmitReport* report) {
  return Emitter(tree, struct_name).run(report);
}

}  // namespace rmpwbc::codegen
