// pat-firmware's log as MCAP (log.path ending in .mcap), written by the non-real-time thread from the control
// thread's TickLogRecords (the tick only fills the fixed-size record; all encoding happens here). The channels
// read like pat-sim's (sim_host/scenarios/pat_run_log.hpp) where the robot has the data:
//   /tf                [foxglove.FrameTransforms] world -> body -> links from the ESTIMATE (estimated base pose,
//                                                 measured joint angles; the IMU's attitude before STEP)
//   /joint_states      [rmpwbc.JointStates]       measured q, qd, tau and the sent q_des, qd_des, kp, kd, tau_ff
//   /sensors           [rmpwbc.SensorFrame]       IMU and motion capture
//   /base_state        [rmpwbc.BaseState]         estimate vs motion capture
//   /controller/status [rmpwbc.ControllerStatus]  phase, contacts, touchdowns, MPC/WBC forces, footstep targets,
//                                                 capsule distance, RMPs, safety (zero outside STEP)
//   /timing            [rmpwbc.Timing]            wake latency, read, control, write, total (us), overrun
//   /lifecycle         [rmpwbc.Lifecycle]         state, reason, fault latched, bus and sensor counters, the
//                                                 safe-off recovery after a bus fault (phase, attempts, confirmed)
// One message per channel per logged record (log.every_ticks). Times: the robot clock (ns). Chunk size, chunk
// duration and compression come from the robot configuration (log.chunk_bytes, log.chunk_seconds,
// log.compression); every chunk is flushed and fdatasync'ed, so a power loss keeps all closed chunks.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "firmware/app/tick_log_record.hpp"
#include "firmware/log/mcap_writer.hpp"

namespace rmpwbc::app {

class FirmwareRunLog {
 public:
  // Returns an error sentence, or empty. options.sync_chunks is set here (the robot's log must survive a power
  // loss).
  std::string open(const std::string& path, log::McapWriterOptions options);
  void record(const TickLogRecord& r);
  std::string close();
  [[nodiscard]] bool isOpen() const { return writer_.isOpen(); }
  // The writer's state for the operator's status: messages, chunks, bytes; after a failed write the error and the
  // messages lost since (the log stops; the control thread never notices).
  [[nodiscard]] const log::McapWriter& writer() const { return writer_; }

 private:
  static constexpr std::uint64_t kChannels = 7;  // messages per record
  log::McapWriter writer_;
  std::uint16_t tf_ = 0, joints_ = 0, sensors_ = 0, base_ = 0, status_ = 0, timing_ = 0, lifecycle_ = 0;
  std::array<bool, 2> was_in_contact_{true, true};
};

}  // namespace rmpwbc::app
