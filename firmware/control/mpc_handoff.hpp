// The MPC's inputs and outputs as plain values, so that the solve can run where the caller decides: inline in the
// controller's tick (the simulator) or on a thread of its own (the robot, where one MPC solve costs ten to twenty
// plain ticks and must not stretch a tick). In both cases the controller applies the result a fixed number of
// ticks after the state it was solved from (LocomotionConfig::mpc_latency_ticks), so robot and simulator see the
// same delay and the simulator stays deterministic.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "firmware/mpc/convex_mpc.hpp"

namespace rmpwbc::control {

// Where the controller's MPC solves run.
enum class MpcExecution : std::uint8_t {
  kInline,    // the controller solves each request itself, at once (result still applied after the latency)
  kExternal,  // a caller takes each request (BipedLocomotionController::newMpcRequest) and hands back the result
};

template <int kHorizon>
struct MpcRequest {
  std::uint64_t sequence = 0;  // 1, 2, ... per controller start; 0: no request yet
  mpc::SrbState state{};
  mpc::MpcCommand command{};
  gait::ContactSchedule<kHorizon> schedule{};
  mpc::MpcFootholds footholds{};
};

struct MpcResult {
  std::uint64_t sequence = 0;  // the request it answers
  mpc::MpcStatus status = mpc::MpcStatus::kDisabled;
  std::array<Eigen::Vector3d, mpc::kNumFeet> forces{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int qp_iterations = 0;
};

// One solve of a request: the only thing an MPC thread does. `output` is the solver's full output (large; owned by
// the caller so that nothing is allocated here).
template <int kHorizon>
void solveMpcRequest(mpc::ConvexMpc<kHorizon>& mpc, const MpcRequest<kHorizon>& request,
                     mpc::MpcOutput<kHorizon>& output, MpcResult& result) {
  result.sequence = request.sequence;
  result.status = mpc.update(request.state, request.command, request.schedule, request.footholds, output);
  result.forces = output.forces;
  result.qp_iterations = output.qp_iterations;
}

}  // namespace rmpwbc::control
