// The operator's gamepad on its own ordinary (non-real-time) thread: finds the configured device (a path, or a
// name among /dev/input/event*), grabs it, reads it with bounded work per poll (hal/gamepad/gamepad_reader.hpp),
// notices its removal and looks for it again every 0.5 s, and publishes the pad's state for the control thread
// through a wait-free mailbox after every poll, so at least every 10 ms while it runs: the control thread takes a
// mailbox that stops advancing as a stalled reader (gamepad.timeout_ms), never as a still pad.
//
// Its own thread rather than the non-real-time service's loop, because that loop writes and syncs the log: a
// slow disk must not make the pad look stale.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "firmware/app/gamepad_config.hpp"
#include "firmware/app/gamepad_snapshot.hpp"
#include "hal/gamepad/gamepad_reader.hpp"
#include "hal/rt/latest_value_mailbox.hpp"

namespace rmpwbc::app {

// What pat-ctl status shows about the reader (the control thread's view comes with the tick record).
struct GamepadReaderStatus {
  bool configured = false;
  bool connected = false;
  std::string state;           // "connected 'name' (/dev/input/event5)" or "absent (why)"
  std::string last_removal;    // why the last device went ("device removed (ENODEV)"), empty before any
  hal::gamepad::GrabStatus grab = hal::gamepad::GrabStatus::kNotAsked;
  std::uint64_t connections = 0;
  std::uint64_t disconnects = 0;
  std::uint64_t frames = 0;
  std::uint64_t events = 0;    // records (axes, keys, others, syncs)
  std::uint64_t bytes = 0;     // read from all devices (the simulator's pad waits for these)
  std::uint64_t garbage_records = 0, garbage_bytes = 0, discarded_frames = 0, unrecovered_drops = 0;
  std::uint64_t limited_polls = 0;
  std::int64_t last_event_ns = -1;  // CLOCK_MONOTONIC of the last frame (-1: none yet)
  std::uint64_t publications = 0;
};

class GamepadService {
 public:
  static constexpr int kPollMs = 10;        // the longest the thread waits: its heartbeat
  static constexpr int kRetryMs = 500;      // how often an absent pad is looked for
  static constexpr std::size_t kPollBytes = 4096;  // bounded work per poll: 170 records

  explicit GamepadService(GamepadConfig config);
  ~GamepadService();
  GamepadService(const GamepadService&) = delete;
  GamepadService& operator=(const GamepadService&) = delete;

  // Where `name:` devices are looked for (/dev/input; tests use a folder of their own).
  void setDeviceFolder(std::string folder) { folder_ = std::move(folder); }
  // Starts the thread (nothing with gamepad.device = none).
  void start();
  void stop();

  // Control thread, wait-free: take the newest snapshot if one arrived (true); latest() is it.
  bool take() { return mailbox_.take(); }
  [[nodiscard]] const GamepadSnapshot& latest() const { return mailbox_.latest(); }

  // Any thread (takes the status mutex; never the control thread).
  [[nodiscard]] GamepadReaderStatus status() const;
  // "gamepad..." lines for pat-ctl status; `now_ns` on CLOCK_MONOTONIC for the last event's age.
  [[nodiscard]] std::string statusText(std::int64_t now_ns) const;

  // One iteration of the thread's loop (tests drive it without the thread): look for the device if absent,
  // else wait up to `wait_ms` and read; then publish.
  void runOnce(int wait_ms);

 private:
  void loop();
  void lookForDevice(std::int64_t now_ns);
  void readDevice(int wait_ms, std::int64_t now_ns);
  void publish();
  void setAbsent(const std::string& why);

  const GamepadConfig config_;
  std::string folder_ = "/dev/input";
  hal::gamepad::GamepadReader reader_;
  hal::rt::LatestValueMailbox<GamepadSnapshot> mailbox_;
  GamepadSnapshot snapshot_{};
  std::int64_t next_attempt_ns_ = 0;
  std::uint64_t frames_seen_ = 0;
  std::thread thread_;
  std::atomic<bool> running_{false};
  GamepadReaderStatus next_{};    // this thread's, copied to status_ after each publication
  mutable std::mutex mutex_;
  GamepadReaderStatus status_{};
};

}  // namespace rmpwbc::app
