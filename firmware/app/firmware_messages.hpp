// The JSON messages of pat-firmware's channels, encoded from the control thread's TickLogRecords on a
// non-real-time thread: one encoder for the MCAP log (firmware_run_log.hpp) and the live view
// (firmware_live_source.hpp), so that both carry the same JSON for the same record. Channels, topics and schemas
// (firmware/log/log_schemas.hpp):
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
// Non-real-time code (allocates).
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "firmware/app/tick_log_record.hpp"
#include "firmware/log/log_schemas.hpp"

namespace rmpwbc::app {

enum class FirmwareChannel : std::uint8_t {
  kTf, kJointStates, kSensors, kBaseState, kControllerStatus, kTiming, kLifecycle
};
inline constexpr std::size_t kFirmwareChannels = 7;

struct FirmwareChannelInfo {
  FirmwareChannel channel;
  const char* topic;
  const log::schemas::NamedSchema& (*schema)();
  const char* rate_key;  // the live view's rate in the robot configuration: live.rate.<rate_key>
};
const std::array<FirmwareChannelInfo, kFirmwareChannels>& firmwareChannels();

class FirmwareMessageEncoder {
 public:
  // The message of `channel` for the record. /controller/status's touchdown flags say whether a foot touched down
  // since this encoder's previous /controller/status message (so each stream, log or live, sees every touchdown
  // whatever its rate).
  std::string encode(FirmwareChannel channel, const TickLogRecord& record);
  void reset() { was_in_contact_ = {true, true}; }

 private:
  std::array<bool, 2> was_in_contact_{true, true};
};

}  // namespace rmpwbc::app
