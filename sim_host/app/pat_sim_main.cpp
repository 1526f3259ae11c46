// pat-sim: run Pat's simulation scenarios from the command line. See --help.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "sim_host/app/pat_scenarios.hpp"

namespace {

constexpr const char* kUsage =
    "usage: pat-sim <scenario> [options]\n"
    "scenarios:\n"
    "  stand                 Pat holds a standing equilibrium (placeholder joint-PD + LQR balance controller)\n"
    "options:\n"
    "  --duration <s>        simulated time (default 10)\n"
    "  --seed <n>            run seed (noise streams derive from it; default 1)\n"
    "  --push-force <N>      push on the base centre of mass (default 0: none)\n"
    "  --push-direction <deg> direction in the transverse plane, 0 = forward (+x), 90 = left (+y) (default 90)\n"
    "  --push-start <s>      (default 3)\n"
    "  --push-duration <s>   (default 0.02)\n"
    "  --height <m>          commanded base height (default 0.45)\n"
    "  --actuation <direct|mit-can>  direct-torque path (default) or motors on the in-process CAN bus\n"
    "  --no-balance          pure joint PD (demonstrates that it topples)\n"
    "  --out <folder>        write stand.csv, stand.json, stand.svg there\n"
    "  --help                this text\n";

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "pat-sim: %s\n(run pat-sim --help for usage)\n", message.c_str());
  std::exit(2);
}

double parseNumber(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) fail("flag " + flag + " needs a number, got '" + text + "'");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rmpwbc::sim;
  if (argc < 2) fail("no scenario given");
  std::string scenario;
  std::string out;
  StandScenarioOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) fail("flag " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--duration") {
      o.duration = parseNumber(a, value());
      if (!(o.duration > 0.0) || o.duration > 3600.0) fail("--duration must be in (0, 3600] s");
    } else if (a == "--seed") {
      const char* v = value();
      char* end = nullptr;
      const unsigned long long s = std::strtoull(v, &end, 10);
      if (end == v || *end != '\0' || v[0] == '-') fail(std::string("--seed needs a non-negative integer, got '") + v + "'");
      o.seed = s;
    } else if (a == "--push-force") {
      o.push_force = parseNumber(a, value());
      if (std::abs(o.push_force) > 1e4) fail("--push-force beyond 10 kN is not a push");
    } else if (a == "--push-direction") {
      o.push_direction_deg = parseNumber(a, value());
    } else if (a == "--push-start") {
      o.push_start = parseNumber(a, value());
      if (o.push_start < 0.0) fail("--push-start must be >= 0");
    } else if (a == "--push-duration") {
      o.push_duration = parseNumber(a, value());
      if (o.push_duration < 0.0) fail("--push-duration must be >= 0");
    } else if (a == "--height") {
      o.base_height = parseNumber(a, value());
      if (o.base_height < 0.3 || o.base_height > 0.5) fail("--height must be in [0.3, 0.5] m");
    } else if (a == "--actuation") {
      const std::string v = value();
      if (v == "mit-can") o.actuation = PatActuation::kMitCan;
      else if (v == "direct") o.actuation = PatActuation::kDirect;
      else fail("--actuation must be mit-can or direct, got '" + v + "'");
    } else if (a == "--no-balance") {
      o.balance = false;
    } else if (a == "--out") {
      out = value();
    } else if (!a.empty() && a[0] == '-') {
      fail("unknown flag '" + a + "'");
    } else if (scenario.empty()) {
      scenario = a;
    } else {
      fail("more than one scenario given ('" + scenario + "', '" + a + "')");
    }
  }
  if (scenario != "stand") fail("unknown scenario '" + scenario + "' (available: stand)");
  try {
    const StandScenarioResult r = runStandScenario(o);
    if (!out.empty()) writeStandOutputs(o, r, out);
    std::printf("stand: %s after %.3f s simulated (%.2f s wall, real-time factor %.1f)\n",
                r.fallen ? "FELL" : "standing", r.simulated_time, r.wall_time, r.real_time_factor);
    if (r.fallen) std::printf("  fell at %.3f s\n", r.fall_time);
    std::printf("  base height: final %.4f m, max |error| %.4f m (command %.3f m), min %.4f m\n",
                r.final_base_height, r.max_height_error, o.base_height, r.min_base_height);
    std::printf("  max lateral excursion %.4f m; self-collisions %llu (min capsule clearance %.4f m)\n",
                r.max_lateral_excursion, static_cast<unsigned long long>(r.self_collisions), r.min_capsule_clearance);
    if (!out.empty()) std::printf("  wrote %s/stand.{csv,json,svg}\n", out.c_str());
    return r.fallen ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pat-sim: %s\n", e.what());
    return 2;
  }
}
