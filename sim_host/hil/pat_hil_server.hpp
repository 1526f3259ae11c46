// `pat-sim hil`: Pat's ODE world served to an external robot program (pat-firmware) over the robot's own
// transports, so that the binary that runs on the robot is the binary that is tested:
//   motors   the emulated MIT-mode motor controllers on a CAN transport the program connects to
//            (a UNIX-domain SOCK_SEQPACKET socket carrying struct can_frame: `can.bus = unix:<path>`)
//   IMU      MIP packets (the 3DM-GX5's) written to a pseudo-terminal, linked at a fixed path (`imu.device`)
//   mocap    the project's 72-byte UDP packets to 127.0.0.1:<port> (`mocap.port`)
//   operator the simulator plays the operator on the program's socket: `hold` at start, `step` after the hold,
//            `stop` at the end (as a person would with pat-ctl), at fixed simulated times; with --script also the
//            script's pat-ctl commands (walk, step, ...) at its simulated times (hil_operator_script.hpp)
//   gamepad  with --gamepad, the operator's pad as a FIFO of input_event records the program reads
//            (`gamepad.device`), written at the script's simulated times (hil_gamepad_fifo.hpp). After each write
//            the simulator waits until the program's reader reports the bytes taken (pat-ctl status,
//            gamepad_bytes) before it answers the period, so the program's control thread sees the pad's report on
//            the same tick in every run, exactly as it takes a `step` queued before the period's answer.
//
// Lockstep (default): the world advances one control period per SYNC frame the program sends after its tick's
// commands (hal/can/lockstep_transport.hpp), and the program waits for this period's sensor samples, so a run is
// deterministic. Real time: the world advances on its own 500 Hz clock whatever the program does.
//
// The robot is held by the base in the air while the program ramps its joints (HOLD); at `step` the simulator
// sets it down on the ground in the standing posture and restarts the clock and the sensor noise from the seed
// (time 0), which is exactly how an in-process `pat-sim push` run starts: from there the two runs see the same
// inputs and, in lockstep, give the same trajectory.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim_host/hil/hil_operator_script.hpp"

namespace rmpwbc::sim {

// What --fault injects from its time on (the firmware-path rows of the fault table, docs/faults-and-bad-input.md):
enum class HilFaultKind : std::uint8_t {
  kSilenceMotor,   // motor:<id>        the motor stops answering
  kSilenceAllMotors,  // motors         every motor stops answering
  kBadFrames,      // frames:<id>       every period a 3-byte frame with the motor's id, an 8-byte garbage frame
                   //                   and a frame from unknown id 0x7E, before the replies
  kLateReplies,    // late:<id>         every second period the motor's reply comes after the period's answer (SYNC):
                   //                   the program's read of that tick misses it, the next read finds two
  kStopImu,        // imu               no more IMU bytes
  kImuBadChecksum, // imu-checksum      every IMU packet with its checksum broken
  kImuFrozen,      // imu-frozen        the IMU repeats one packet (identical bytes) every period
  kStopMocap,      // mocap             no more mocap datagrams
  kMocapNan,       // mocap-nan         the mocap height is NaN (a well-formed datagram)
  kImuNan,         // imu-nan           the gyroscope's x field is NaN in every packet (checksum correct)
  kImuAccelBias,   // imu-accel-bias    +150 m/s^2 on the body x acceleration (within the sensor's range)
  kEncoderSlip,    // encoder-slip:<id> the motor's position reads +3 rad (joint side) off
  kFullScale,      // full-scale:<id>   the motor's replies carry full-scale codes in every field (no NaN exists
                   //                   in the MIT reply; this is what a reading beyond range looks like)
  kTorqueAtLimit,  // torque-limit:<id> the motor's replies report its torque limit (full-scale code)
  kErrorCode,      // error-code:<id>   the motor answers with the 8-byte reply variant and error code 3
  kVelocityFullScale,  // velocity-full-scale:<id> the motor's replies carry the velocity's full-scale code (0xFFF):
                   //                   a reading clamped at +v_max, i.e. "at least this fast"
  kBusOff,         // bus-off           the bus controller goes bus-off: one error frame (CAN_ERR_BUSOFF) ahead of
                   //                   the period's replies, then it restarts at once (restart-ms)
  kCanClosed,      // can-closed        the simulator closes its end of the CAN socket (the interface is gone) and
                   //                   ends the run
  kBusOffFor,      // bus-off-for:<ms>  the controller goes bus-off and stays off for <ms>: one CAN_ERR_BUSOFF error
                   //                   frame, then every frame of the program is lost (the motors never see it,
                   //                   they keep their last command) and no reply comes back; then the bus restarts
                   //                   (restart-ms) and works again
};

struct HilFault {
  HilFaultKind kind = HilFaultKind::kSilenceMotor;
  int motor_id = 0;     // kSilenceMotor, kBadFrames, kLateReplies
  int duration_ms = 0;  // kBusOffFor
  double time = 0.0;    // s after the release (controller time)
};

struct HilOptions {
  bool lockstep = true;
  double pace = 0.0;              // lockstep only: at most this many times real time (0: as fast as the program
                                  // answers); the wait falls in the program's read of its sensors
  std::string can_socket = "/tmp/pat-hil/can0";
  std::string imu_link = "/tmp/pat-hil/imu";        // symlink to the pseudo-terminal's slave
  int mocap_port = 24601;
  std::string operator_socket = "/tmp/pat-hil/operator.sock";
  double hold_time = 1.5;         // s of HOLD (simulated) before `step`; the program refuses it before its ramp ends
  bool step = true;               // false (--no-step): the robot stays held in HOLD; the bus is read back and the
                                  // run's duration counted from the end of hold_time on
  double duration = 10.0;         // s after the release
  std::uint64_t seed = 1;
  double push_force = 0.0;        // N; 0: none
  double push_direction_deg = 90.0;
  double push_start = 2.462;      // s after the release (T2 with pat.cfg)
  double push_duration = 0.02;
  std::vector<HilFault> faults;
  std::vector<int> absent_motors;  // motor ids that never answer (the program must refuse to start)
  std::string gamepad_fifo;       // --gamepad: the pad's FIFO (empty: no pad)
  std::vector<HilAction> script;  // --script: the operator's actions after the release
  std::string out;                // folder for hil.csv and hil.json; empty: none
  double connect_timeout = 20.0;  // s: how long to wait for the program (its socket, its CAN connection)
};

struct HilResult {
  bool completed = false;         // ran the whole duration with the program answering
  std::string error;              // why not, if not
  bool fallen = false;
  double fall_time = -1.0;
  std::uint64_t self_collisions = 0;
  double max_penetration = 0.0;
  double min_capsule_clearance = 0.0;
  double simulated_time = 0.0;    // after the release
  std::uint64_t ticks = 0;        // control periods run in all (hold included)
  std::uint64_t frames = 0;       // CAN frames taken from the program (SYNC excluded)
  std::string final_status;       // the program's `status` at the end
  bool stepped = false;           // the program accepted `step`
  // What the program put on the bus after the run (or after its own stop, if it stopped first).
  std::uint64_t damping_commands = 0, zero_torque_commands = 0, other_commands = 0, commands_after_exit = 0;
  std::array<std::uint32_t, 6> exits{};
  // bus-off-for: when the bus came back (s after the release; -1: never), the program's frames lost while it was
  // off, and which motors were still in motor mode at the end (what the motors did, not what the program said).
  double bus_back_time = -1.0;
  std::uint64_t frames_lost = 0;
  std::array<bool, 6> motor_mode_at_end{};
  // --script: one line per action done, with its outcome (pat-ctl's answer, the bytes the program's reader took).
  std::vector<std::string> script_log;
  std::size_t script_not_done = 0;  // actions after the run's end (or after a stop of the program)
  [[nodiscard]] bool success() const { return completed && !fallen && self_collisions == 0; }
};

HilResult runHilServer(const HilOptions& options);

// pat-sim hil [options]: parses the command line (strict: unknown or malformed options are errors, exit 2), runs
// the server, prints the summary. Returns the exit code: 0 recovered/standing, 1 fell, collided or the program
// failed, 2 bad input.
int runHilCommand(int argc, char** argv);

}  // namespace rmpwbc::sim
