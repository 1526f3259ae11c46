// PLACEHOLDER stand controller for the simulator, until the whole-body controller exists. Not the paper's
// controller; it lives in sim_host/ on purpose.
//
// What it sends: per joint an MIT-mode command
//     q_des = q*,  qd_des = 0,  kp, kd (joint PD, run by the motor at its own rate),
//     tau_ff = tau* + balance feed-forward
// with (q*, tau*) a static double-support equilibrium (stand_equilibrium.hpp: base upright at the commanded height,
// CoM over the feet, gravity-balancing torques).
//
// Why a joint PD alone does not stand. With two point feet the robot in double support has 12 - 6 = 6 degrees
// of freedom but only 5 are fixed by the joint angles: locked joints leave the whole robot free to rotate as one
// rigid body about the line through the two feet. That rotation (pitch, for feet side by side) is an inverted
// pendulum no joint PD sees: joint angles do not change when it starts. (test_sim_stand shows the pure PD stand,
// `balance = false`, toppling within a second.) Standing still on point feet needs feedback of the body's
// orientation and position: the joints must move the torso (the only "flywheel" a point-foot robot has) against
// the tipping.
//
// The balance feed-forward: an LQR on the base state. In double support with the feet fixed the base pose is a
// complete set of coordinates (the leg joints follow by inverse kinematics), so the state is
//     x = (base position - p*, base rotation vector w.r.t. upright, base linear and angular velocity, body frame)
// and the model, linearised at start-up from the generated rigid-body model by finite differences of the
// contact-constrained dynamics
//     [M  -Jc^T; Jc  0] [vdot; f] = [S^T tau - bias - gravity; -Jc_dot v],
// includes the joint PD above (the joints' deviation and rate are linear in x), so the LQR designs only the
// extra torque. Discretised at the control period (zero-order hold), gains from the discrete Riccati equation.
// The measured state (no estimator, a placeholder): IMU orientation and rate, and the base position and velocity
// from the leg kinematics with the feet assumed where the equilibrium put them (or, optionally, motion capture:
// its 1 cm/s-class velocity noise is too much for these gains).
//
// Tick path: a 6x12 matrix-vector product; nothing allocates.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "sim_host/stand/stand_equilibrium.hpp"

namespace rmpwbc::sim {

template <class Robot>
class JointPdStandController {
 public:
  static constexpr int kJoints = Robot::kNumJoints;
  static constexpr int kFeet = Robot::kNumFeet;
  static constexpr int kNv = Robot::kNv;
  static constexpr int kState = 12;
  using JointVector = typename Robot::JointVector;
  using StateVector = Eigen::Matrix<double, kState, 1>;
  using StateMatrix = Eigen::Matrix<double, kState, kState>;
  using InputMatrix = Eigen::Matrix<double, kState, kJoints>;
  using GainMatrix = Eigen::Matrix<double, kJoints, kState>;

  struct Settings {
    JointVector posture = JointVector::Zero();  // nominal joint angles (the IK seed and foot placement)
    double base_height = 0.45;                  // m, commanded
    double foot_height = 0.0;                   // m, foot frame height on the ground (the foot sphere radius)
    JointVector kp = JointVector::Constant(20.0);  // N m/rad, joint PD sent to the motors
    JointVector kd = JointVector::Constant(0.5);   // N m s/rad
    bool balance = true;                        // false: joint PD + gravity torques only (does not stand)
    double control_period = 0.002;              // s
    // LQR weights: 1 / (acceptable deviation)^2 per state group, and per joint torque.
    double q_position = 1.0 / (0.01 * 0.01);
    double q_rotation = 1.0 / (0.05 * 0.05);
    double q_linear_velocity = 1.0 / (0.1 * 0.1);
    double q_angular_velocity = 1.0 / (0.5 * 0.5);
    // 1 N m, not more: with 3 N m the gains turn the first ticks' sensor noise into a kick that topples the robot
    // for 2 of seeds 1-10 (pat-sim stand --push-force 20 --seed 3 fell at 0.38 s); with 1 N m all ten stand.
    double r_torque = 1.0 / (1.0 * 1.0);
    JointVector effort_limit = JointVector::Constant(1e9);  // N m, clamp of the feed-forward
    // Orientation filter: the IMU attitude is blended into a gyro-propagated estimate with this time constant (s),
    // which averages the attitude output's white noise; 0 uses the raw attitude.
    double orientation_filter_time_constant = 0.1;
    // Weight of the IMU against the leg kinematics in the state (m per rad): small, so the encoders decide every
    // direction they can see.
    double imu_weight = 0.02;
    // Where the base state comes from: false (default) leg kinematics + IMU with the feet assumed at their
    // equilibrium positions (see kinematicState); true: motion capture + IMU.
    bool state_from_mocap = false;
  };

  struct Status {
    StateVector state_error = StateVector::Zero();
    JointVector balance_torque = JointVector::Zero();
  };

  explicit JointPdStandController(const Settings& settings) : settings_(settings) {
    equilibrium_ = computeStandEquilibrium<Robot>(settings.posture, settings.base_height, settings.foot_height);
    linearise();
    if (settings.balance) solveLqr();
  }

  bool update(const io::SensorFrame<kJoints>& sensors, io::CommandFrame<kJoints>& commands) {
    // The IMU sample is `delay` ticks old: the state is estimated at its time, from the joint readings of the
    // same tick (kept in a short history), and brought to now with the linear model and the balance torques
    // sent since (a predictor; exact for the linear model, and it keeps the torso's fast motion, which the
    // encoders see at once, consistent with the gyro, which sees it late).
    history_head_ = (history_head_ + 1) % kHistory;
    joint_position_history_[static_cast<std::size_t>(history_head_)] = sensors.joint_position;
    joint_velocity_history_[static_cast<std::size_t>(history_head_)] = sensors.joint_velocity;
    const double latency = 1e-9 * static_cast<double>(sensors.timestamp_ns - sensors.imu.timestamp_ns);
    const int delay = std::clamp(static_cast<int>(std::lround(latency / settings_.control_period)), 0,
                                 std::min(kHistory - 1, ticks_seen_));
    ++ticks_seen_;
    filterOrientation(sensors);
    StateVector x;
    if (settings_.state_from_mocap) {
      const Eigen::Quaterniond r = orientation_;
      const Eigen::AngleAxisd aa(r);
      x.template segment<3>(0) = sensors.mocap.position - equilibrium_.q.template head<3>();
      x.template segment<3>(3) = aa.angle() * aa.axis();
      x.template segment<3>(6) = r.toRotationMatrix().transpose() * sensors.mocap.velocity;
      x.template segment<3>(9) = sensors.imu.angular_velocity;
    } else {
      const auto slot = static_cast<std::size_t>((history_head_ - delay + kHistory) % kHistory);
      kinematicState(joint_position_history_[slot], joint_velocity_history_[slot], sensors.imu.angular_velocity, x);
    }
    for (int k = delay; k >= 1; --k) {
      x = a_d_ * x + b_d_ * balance_history_[static_cast<std::size_t>((history_head_ - k + kHistory) % kHistory)];
    }
    status_.state_error = x;
    if (settings_.balance && x.allFinite()) {
      status_.balance_torque = -gain_ * x;
    } else {
      status_.balance_torque.setZero();
    }
    balance_history_[static_cast<std::size_t>(history_head_)] = status_.balance_torque;
    for (int j = 0; j < kJoints; ++j) {
      auto& c = commands.joints[static_cast<std::size_t>(j)];
      c.q_des = equilibrium_.q[7 + j];
      c.qd_des = 0.0;
      c.kp = settings_.kp[j];
      c.kd = settings_.kd[j];
      const double limit = settings_.effort_limit[j];
      c.tau_ff = std::clamp(equilibrium_.tau[j] + status_.balance_torque[j], -limit, limit);
      c.enable = true;
    }
    return true;
  }

  [[nodiscard]] const StandEquilibrium<Robot>& equilibrium() const { return equilibrium_; }
  [[nodiscard]] const GainMatrix& gain() const { return gain_; }
  [[nodiscard]] const StateMatrix& closedLoopDiscrete() const { return closed_loop_; }
  [[nodiscard]] const StateMatrix& openLoopDiscrete() const { return a_d_; }
  [[nodiscard]] const Status& status() const { return status_; }
  [[nodiscard]] const Settings& settings() const { return settings_; }

 private:
  static Eigen::Quaterniond expMap(const Eigen::Vector3d& w) {
    const double a = w.norm();
    return a > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(a, w / a)) : Eigen::Quaterniond::Identity();
  }

  void filterOrientation(const io::SensorFrame<kJoints>& sensors) {
    // At the IMU sample's own time (the state is estimated there, see update()).
    const Eigen::Vector3d w = sensors.imu.angular_velocity;
    const Eigen::Quaterniond now = sensors.imu.orientation.normalized();
    const double tc = settings_.orientation_filter_time_constant;
    if (!orientation_initialised_ || !(tc > 0.0)) {
      orientation_ = now;
      orientation_initialised_ = true;
      return;
    }
    orientation_ = (orientation_ * expMap(w * settings_.control_period)).normalized();
    const Eigen::AngleAxisd e(orientation_.conjugate() * now);
    const double alpha = std::min(1.0, settings_.control_period / tc);
    orientation_ = (orientation_ * expMap(alpha * e.angle() * e.axis())).normalized();
  }

  // Base state from the joint encoders and the IMU, with the feet where the equilibrium put them. With both
  // feet fixed, the encoders determine the base pose and twist except for one direction (the rigid rotation about
  // the line through the feet); the IMU fills that one in. So pose and twist are least-squares solutions of
  //   feet:  p + R r_f(q) = p_f*      (r_f: foot relative to the base origin, world axes)
  //   IMU:   R = R_imu                (weight imu_weight, in metres per radian)
  // linearised about R_imu, and of
  //   feet:  J_f v = 0                (v = (v_b, w_b, qd), qd measured)
  //   gyro:  w_b = w_gyro             (weight imu_weight)
  // Encoder-grade precision and no latency in the five directions the joints see; the IMU's noise and latency
  // only reach the slow tipping direction.
  void kinematicState(const JointVector& joint_position, const JointVector& joint_velocity,
                      const Eigen::Vector3d& gyro, StateVector& x) {
    const Eigen::Quaterniond r = orientation_;
    typename Robot::ConfigVector q;
    q.template head<3>().setZero();
    q.template segment<4>(3) = r.coeffs();
    q.template tail<kJoints>() = joint_position;
    typename Robot::TangentVector v = Robot::TangentVector::Zero();
    v.template tail<kJoints>() = joint_velocity;
    Robot::updateKinematics(data_, q, v);
    Robot::computeFootKinematics(data_);
    const double w2 = settings_.imu_weight * settings_.imu_weight;
    Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 6> hv = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> gv = Eigen::Matrix<double, 6, 1>::Zero();
    for (int f = 0; f < kFeet; ++f) {
      const Eigen::Vector3d rf = data_.foot_position[f];  // base origin at zero
      Eigen::Matrix<double, 3, 6> a;
      a.template leftCols<3>().setIdentity();
      a.template rightCols<3>() << 0.0, rf.z(), -rf.y(), -rf.z(), 0.0, rf.x(), rf.y(), -rf.x(), 0.0;  // -[rf]x
      h += a.transpose() * a;
      g += a.transpose() * (equilibrium_.foot_position[f] - rf);
      const Eigen::Matrix<double, 3, 6> jb = data_.foot_jacobian[f].template leftCols<6>();
      hv += jb.transpose() * jb;
      gv -= jb.transpose() * (data_.foot_jacobian[f] * v);
    }
    h.template bottomRightCorner<3, 3>() += w2 * Eigen::Matrix3d::Identity();
    hv.template bottomRightCorner<3, 3>() += w2 * Eigen::Matrix3d::Identity();
    gv.template tail<3>() += w2 * gyro;
    const Eigen::Matrix<double, 6, 1> pose = h.ldlt().solve(g);
    const Eigen::Quaterniond r_est = (expMap(pose.template tail<3>()) * r).normalized();
    const Eigen::AngleAxisd aa(r_est);
    x.template segment<3>(0) = pose.template head<3>() - equilibrium_.q.template head<3>();
    x.template segment<3>(3) = aa.angle() * aa.axis();
    x.template segment<6>(6) = hv.ldlt().solve(gv);
  }

  // The robot at base deviation (dp, dtheta) and base twist nu with the feet fixed: joints by IK, joint rates
  // from the contact constraint. Returns false if the IK failed.
  bool constrainedState(const StateVector& x, typename Robot::ConfigVector& q, typename Robot::TangentVector& v) {
    q = equilibrium_.q;
    q.template head<3>() += x.template segment<3>(0);
    const Eigen::Vector3d th = x.template segment<3>(3);
    const Eigen::Quaterniond r =
        th.norm() > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(th.norm(), th / th.norm())) : Eigen::Quaterniond::Identity();
    q.template segment<4>(3) = r.coeffs();
    if (detail::solveFeetIk<Robot>(data_, q, equilibrium_.foot_position) > 1e-10) return false;
    v.setZero();
    v.template head<6>() = x.template tail<6>();
    Robot::updateKinematics(data_, q, v);
    Robot::computeFootKinematics(data_);
    Eigen::Matrix<double, 3 * kFeet, kNv> jc;
    for (int f = 0; f < kFeet; ++f) jc.template block<3, kNv>(3 * f, 0) = data_.foot_jacobian[f];
    v.template tail<kJoints>() =
        -jc.template rightCols<kJoints>().fullPivLu().solve(jc.template leftCols<6>() * v.template head<6>());
    return true;
  }

  // Base acceleration of the contact-constrained dynamics with joint torques = PD around q* + tau* + u.
  Eigen::Matrix<double, 6, 1> baseAcceleration(const StateVector& x, const JointVector& u) {
    typename Robot::ConfigVector q;
    typename Robot::TangentVector v;
    if (!constrainedState(x, q, v)) throw std::runtime_error("stand controller: IK failed while linearising");
    Robot::updateKinematics(data_, q, v);
    Robot::computeMassMatrix(data_);
    Robot::computeBias(data_);
    Robot::computeGravity(data_);
    Robot::computeFootKinematics(data_);
    constexpr int nc = 3 * kFeet;
    Eigen::Matrix<double, kNv + nc, kNv + nc> kkt = Eigen::Matrix<double, kNv + nc, kNv + nc>::Zero();
    Eigen::Matrix<double, kNv + nc, 1> rhs = Eigen::Matrix<double, kNv + nc, 1>::Zero();
    kkt.template topLeftCorner<kNv, kNv>() = data_.mass_matrix;
    for (int f = 0; f < kFeet; ++f) {
      kkt.template block<kNv, 3>(0, kNv + 3 * f) = -data_.foot_jacobian[f].transpose();
      kkt.template block<3, kNv>(kNv + 3 * f, 0) = data_.foot_jacobian[f];
      rhs.template segment<3>(kNv + 3 * f) = -data_.foot_jdot_qdot[f];
    }
    const JointVector tau = equilibrium_.tau + u +
                            settings_.kp.cwiseProduct(equilibrium_.q.template tail<kJoints>() - q.template tail<kJoints>()) -
                            settings_.kd.cwiseProduct(v.template tail<kJoints>());
    rhs.template head<kNv>() = -data_.bias - data_.gravity;
    rhs.template segment<kJoints>(6) += tau;
    const Eigen::Matrix<double, kNv + nc, 1> sol = kkt.fullPivLu().solve(rhs);
    return sol.template head<6>();
  }

  void linearise() {
    StateMatrix a = StateMatrix::Zero();
    InputMatrix b = InputMatrix::Zero();
    a.template block<6, 6>(0, 6).setIdentity();
    const double eps = 1e-6;
    for (int i = 0; i < kState; ++i) {
      StateVector dx = StateVector::Zero();
      dx[i] = eps;
      a.template block<6, 1>(6, i) =
          (baseAcceleration(dx, JointVector::Zero()) - baseAcceleration(-dx, JointVector::Zero())) / (2.0 * eps);
    }
    for (int j = 0; j < kJoints; ++j) {
      JointVector du = JointVector::Zero();
      du[j] = 1.0;
      b.template block<6, 1>(6, j) = baseAcceleration(StateVector::Zero(), du) - baseAcceleration(StateVector::Zero(), -du);
      b.template block<6, 1>(6, j) *= 0.5;
    }
    // Zero-order hold at the control period (series to third order; |A T| is small).
    const double t = settings_.control_period;
    const StateMatrix at = a * t;
    a_d_ = StateMatrix::Identity() + at + at * at / 2.0 + at * at * at / 6.0;
    b_d_ = (StateMatrix::Identity() * t + at * t / 2.0 + at * at * t / 6.0) * b;
    closed_loop_ = a_d_;
  }

  void solveLqr() {
    StateMatrix q = StateMatrix::Zero();
    for (int k = 0; k < 3; ++k) {
      q(k, k) = settings_.q_position;
      q(3 + k, 3 + k) = settings_.q_rotation;
      q(6 + k, 6 + k) = settings_.q_linear_velocity;
      q(9 + k, 9 + k) = settings_.q_angular_velocity;
    }
    const Eigen::Matrix<double, kJoints, kJoints> r =
        Eigen::Matrix<double, kJoints, kJoints>::Identity() * settings_.r_torque;
    StateMatrix p = q;
    bool converged = false;
    for (int it = 0; it < 100000; ++it) {
      const Eigen::Matrix<double, kJoints, kJoints> s = r + b_d_.transpose() * p * b_d_;
      const GainMatrix k = s.ldlt().solve(b_d_.transpose() * p * a_d_);
      const StateMatrix p_next = q + a_d_.transpose() * p * (a_d_ - b_d_ * k);
      const double change = (p_next - p).norm();
      p = 0.5 * (p_next + p_next.transpose());
      gain_ = k;
      if (change <= 1e-10 * p.norm()) {
        converged = true;
        break;
      }
    }
    if (!converged || !gain_.allFinite()) throw std::runtime_error("stand controller: the Riccati iteration failed");
    closed_loop_ = a_d_ - b_d_ * gain_;
  }

  Settings settings_;
  typename Robot::Data data_;
  StandEquilibrium<Robot> equilibrium_;
  StateMatrix a_d_ = StateMatrix::Identity();
  InputMatrix b_d_ = InputMatrix::Zero();
  StateMatrix closed_loop_ = StateMatrix::Identity();
  GainMatrix gain_ = GainMatrix::Zero();
  Status status_;
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
  bool orientation_initialised_ = false;
  static constexpr int kHistory = 8;  // ticks of joint readings and balance torques kept for the predictor
  std::array<JointVector, kHistory> joint_position_history_{};
  std::array<JointVector, kHistory> joint_velocity_history_{};
  std::array<JointVector, kHistory> balance_history_{};
  int history_head_ = 0;
  int ticks_seen_ = 0;
};

}  // namespace rmpwbc::sim
