// uinput_gamepad: a virtual Xbox-style gamepad made with the kernel's uinput (/dev/uinput), for the kernel test
// bench (scripts/kernel-test/steps/60-gamepad.sh): the firmware's real evdev path (discovery by name, EVIOCGRAB,
// EVIOCGABS, reading, removal) against a device the kernel's input core delivers, with no hardware.
//
//   uinput_gamepad [--name NAME]     then, one command per line on stdin:
//     report CODE=value ...          one report: the events and SYN_REPORT (codes: ABS_*, BTN_* names or numbers)
//     check-grab                     opens the device as a second reader and tries EVIOCGRAB: EBUSY while
//                                    pat-firmware holds it
//     quit (or end of input)         destroys the device (the pad is unplugged), exits 0
// Prints what it did on stdout ("uinput_gamepad: created 'NAME' as /dev/input/event3", "uinput_gamepad: destroyed").
// Exit 1 when /dev/uinput cannot be used, 2 on a bad command line.
#include <dirent.h>
#include <fcntl.h>
#include <linux/uinput.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/gamepad/input_event_codes.hpp"

namespace {

using rmpwbc::hal::gamepad::CodeKind;
using rmpwbc::hal::gamepad::parseEventCode;

bool ioctlOk(int fd, unsigned long request, long argument, const char* what) {
  if (::ioctl(fd, request, argument) == 0) return true;
  std::printf("uinput_gamepad: %s: %s\n", what, std::strerror(errno));
  return false;
}

bool setupAxis(int fd, int code, int minimum, int maximum, int fuzz, int flat) {
  uinput_abs_setup a{};
  a.code = static_cast<__u16>(code);
  a.absinfo.minimum = minimum;
  a.absinfo.maximum = maximum;
  a.absinfo.fuzz = fuzz;
  a.absinfo.flat = flat;
  return ioctlOk(fd, UI_SET_ABSBIT, code, "UI_SET_ABSBIT") && ::ioctl(fd, UI_ABS_SETUP, &a) == 0;
}

bool emit(int fd, int type, int code, int value) {
  input_event e{};
  e.type = static_cast<__u16>(type);
  e.code = static_cast<__u16>(code);
  e.value = value;
  return ::write(fd, &e, sizeof e) == static_cast<ssize_t>(sizeof e);
}

// The event node the input core made for our device: /sys/devices/virtual/input/<sysname>/eventN.
std::string eventNode(int fd) {
  char sysname[64] = {};
  if (::ioctl(fd, UI_GET_SYSNAME(sizeof sysname - 1), sysname) < 0) return {};
  const std::string dir = std::string("/sys/devices/virtual/input/") + sysname;
  std::string node;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) {
      if (std::strncmp(e->d_name, "event", 5) == 0) node = std::string("/dev/input/") + e->d_name;
    }
    ::closedir(d);
  }
  return node;
}

}  // namespace

int main(int argc, char** argv) {
  std::string name = "rmpwbc virtual pad";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--name" && i + 1 < argc) {
      name = argv[++i];
    } else {
      std::fprintf(stderr, "usage: uinput_gamepad [--name NAME] < commands (report CODE=value ..., check-grab, quit)\n");
      return 2;
    }
  }
  const int fd = ::open("/dev/uinput", O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    std::printf("uinput_gamepad: /dev/uinput: %s (is the uinput module loaded?)\n", std::strerror(errno));
    return 1;
  }
  bool ok = ioctlOk(fd, UI_SET_EVBIT, EV_KEY, "UI_SET_EVBIT EV_KEY") && ioctlOk(fd, UI_SET_EVBIT, EV_ABS, "UI_SET_EVBIT EV_ABS");
  for (int key : {BTN_SOUTH, BTN_EAST, BTN_NORTH, BTN_WEST, BTN_TL, BTN_TR, BTN_SELECT, BTN_START, BTN_MODE, BTN_THUMBL,
                  BTN_THUMBR}) {
    ok = ok && ioctlOk(fd, UI_SET_KEYBIT, key, "UI_SET_KEYBIT");
  }
  // Sticks of 11 bits (-1024..1023, flat 32), as cheaper pads have, and not xpad's 16 (the firmware's defaults when
  // it cannot ask): the stick values the firmware reports then show that it normalised with what EVIOCGABS said.
  // Triggers 0..255, the d-pad -1..1.
  for (int axis : {ABS_X, ABS_Y, ABS_RX, ABS_RY}) ok = ok && setupAxis(fd, axis, -1024, 1023, 4, 32);
  for (int axis : {ABS_Z, ABS_RZ}) ok = ok && setupAxis(fd, axis, 0, 255, 0, 0);
  for (int axis : {ABS_HAT0X, ABS_HAT0Y}) ok = ok && setupAxis(fd, axis, -1, 1, 0, 0);
  uinput_setup setup{};
  setup.id.bustype = BUS_VIRTUAL;
  setup.id.vendor = 0x0001;
  setup.id.product = 0x0001;
  setup.id.version = 1;
  std::snprintf(setup.name, sizeof setup.name, "%s", name.c_str());
  ok = ok && ::ioctl(fd, UI_DEV_SETUP, &setup) == 0 && ioctlOk(fd, UI_DEV_CREATE, 0, "UI_DEV_CREATE");
  if (!ok) {
    std::printf("uinput_gamepad: could not create the device\n");
    return 1;
  }
  // The node appears when udev-less devtmpfs has made it: wait for it (at most 5 s).
  std::string node;
  for (int i = 0; i < 500 && (node.empty() || ::access(node.c_str(), F_OK) != 0); ++i) {
    node = eventNode(fd);
    if (node.empty() || ::access(node.c_str(), F_OK) != 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf("uinput_gamepad: created '%s' as %s\n", name.c_str(), node.empty() ? "(no event node)" : node.c_str());
  std::fflush(stdout);

  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream words(line);
    std::string command;
    if (!(words >> command)) continue;
    if (command == "quit") break;
    if (command == "check-grab") {
      const int second = ::open(node.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
      if (second < 0) {
        std::printf("uinput_gamepad: check-grab: open %s: %s\n", node.c_str(), std::strerror(errno));
      } else if (::ioctl(second, EVIOCGRAB, 1) == 0) {
        std::printf("uinput_gamepad: check-grab: nobody had grabbed it (EVIOCGRAB succeeded)\n");
        ::ioctl(second, EVIOCGRAB, 0);
      } else {
        std::printf("uinput_gamepad: check-grab: %s\n", errno == EBUSY ? "EBUSY (grabbed by another process)" : std::strerror(errno));
      }
      if (second >= 0) ::close(second);
    } else if (command == "report") {
      std::string item;
      std::string done;
      bool good = true;
      while (words >> item) {
        const auto eq = item.find('=');
        const std::string code_name = item.substr(0, eq == std::string::npos ? item.size() : eq);
        const int value = eq == std::string::npos ? 0 : std::atoi(item.c_str() + eq + 1);
        int code = parseEventCode(code_name, CodeKind::kAxis);
        int type = EV_ABS;
        if (code_name.rfind("ABS_", 0) != 0 || code < 0) {
          code = parseEventCode(code_name, CodeKind::kButton);
          type = EV_KEY;
        }
        if (code < 0 || eq == std::string::npos) {
          std::printf("uinput_gamepad: report: bad item '%s'\n", item.c_str());
          good = false;
          break;
        }
        good = good && emit(fd, type, code, value);
        done += " " + item;
      }
      good = good && emit(fd, EV_SYN, SYN_REPORT, 0);
      std::printf("uinput_gamepad: report%s: %s\n", done.c_str(), good ? "sent" : "FAILED");
    } else {
      std::printf("uinput_gamepad: unknown command '%s'\n", command.c_str());
    }
    std::fflush(stdout);
  }
  ::ioctl(fd, UI_DEV_DESTROY);
  ::close(fd);
  std::printf("uinput_gamepad: destroyed '%s'\n", name.c_str());
  return 0;
}
