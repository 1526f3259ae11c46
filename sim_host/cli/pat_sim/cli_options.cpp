#include "sim_host/cli/pat_sim/cli_options.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <system_error>

#include "firmware/config/strict_number.hpp"

namespace rmpwbc::sim::cli {
namespace {

std::string rangeText(double min, double max) {
  std::ostringstream s;
  s << "[" << min << ", " << max << "]";
  return s.str();
}

}  // namespace

CLI::Option* addReal(CLI::App& app, const std::string& name, double& target, const std::string& help, double min,
                     double max) {
  auto parse = [name, &target, min, max](const std::string& text) {
    std::string why;
    const std::optional<double> v = config::parseStrictDouble(text, why);
    if (!v) throw CLI::ValidationError(name, why + " (a decimal number is expected)");
    if (*v < min || *v > max) throw CLI::ValidationError(name, text + " is outside " + rangeText(min, max));
    target = *v;
  };
  return app.add_option_function<std::string>(name, parse, help)->type_name("NUMBER");
}

CLI::Option* addInteger(CLI::App& app, const std::string& name, long long& target, const std::string& help,
                        long long min, long long max) {
  auto parse = [name, &target, min, max](const std::string& text) {
    std::string why;
    const std::optional<long long> v = config::parseStrictInteger<long long>(text, why);
    if (!v) throw CLI::ValidationError(name, why + " (a decimal integer is expected)");
    if (*v < min || *v > max) {
      throw CLI::ValidationError(name, text + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    target = *v;
  };
  return app.add_option_function<std::string>(name, parse, help)->type_name("INT");
}

CLI::Option* addSeed(CLI::App& app, std::uint64_t& target) {
  auto parse = [&target](const std::string& text) {
    std::string why;
    const std::optional<std::uint64_t> v = config::parseStrictInteger<std::uint64_t>(text, why);
    if (!v) throw CLI::ValidationError("--seed", why + " (a decimal integer 0 to 2^64 - 1 is expected)");
    target = *v;
  };
  return app.add_option_function<std::string>("--seed", parse, "run seed; every noise stream derives from it (default 1)")
      ->type_name("INT");
}

CLI::Option* addChoice(CLI::App& app, const std::string& name, std::string& target, const std::string& help,
                       const std::vector<std::string>& choices) {
  return app.add_option(name, target, help)->check(CLI::IsMember(choices))->type_name("WORD");
}

void prepareOutputFolder(const std::string& folder) {
  if (folder.empty()) throw UsageError("--out needs a folder");
  std::error_code ec;
  const std::filesystem::path path(folder);
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec)) {
    throw UsageError("--out " + folder + ": exists and is not a folder");
  }
  std::filesystem::create_directories(path, ec);
  if (ec) throw UsageError("--out " + folder + ": cannot create the folder (" + ec.message() + ")");
  const std::filesystem::path probe = path / ".pat-sim-write-probe";
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    if (!out || !(out << "probe") || !out.flush()) {
      throw UsageError("--out " + folder + ": the folder is not writable");
    }
  }
  std::filesystem::remove(probe, ec);
}

void checkPushWithinRun(double push_start, double push_duration, double run_duration) {
  std::ostringstream why;
  if (push_start >= run_duration) {
    why << "the push starts at " << push_start << " s, not before the run ends (--duration " << run_duration << " s)";
  } else if (push_start + push_duration > run_duration) {
    why << "the push ends at " << push_start + push_duration << " s, after the run ends (--duration " << run_duration
        << " s)";
  } else {
    return;
  }
  throw UsageError(why.str());
}

int runCommandLine(const std::string& program, const std::string& description,
                   const std::vector<CommandFactory>& factories, int argc, char** argv) {
  CLI::App root(description, program);
  root.require_subcommand(1);
  root.footer("Exit code 0 on success, 1 when the robot fell or collided, 2 on bad input. Each scenario has its own "
              "options: " + program + " <scenario> --help.");
  std::vector<Command> commands;
  commands.reserve(factories.size());
  for (CommandFactory factory : factories) commands.push_back(factory(root));

  auto selected = [&]() -> const Command* {
    for (const Command& c : commands) {
      if (c.app->parsed()) return &c;
    }
    return nullptr;
  };
  auto usage = [&](const std::string& message) {
    const Command* c = selected();
    const std::string who = c ? program + " " + c->app->get_name() : program;
    std::fprintf(stderr, "%s: %s\n(run %s --help for usage)\n", who.c_str(), message.c_str(), who.c_str());
    return 2;
  };
  // An unknown first word is a misspelt scenario: say which exist (CLI11 would only say one is required).
  if (argc >= 2 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const Command& c : commands) {
      known = known || c.app->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + c.app->get_name();
    }
    if (!known) return usage(std::string("unknown scenario '") + argv[1] + "' (available: " + names + ")");
  }
  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(root.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(root.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return 0;
  } catch (const CLI::ExtrasError& e) {
    // Name the options this scenario does not take, rather than CLI11's generic "not expected".
    const Command* c = selected();
    if (c == nullptr) return usage(e.what());
    std::string options;
    for (const std::string& arg : c->app->remaining()) {
      if (!arg.empty() && arg[0] == '-') options += (options.empty() ? "" : ", ") + arg;
    }
    if (options.empty()) return usage(std::string(e.what()));
    return usage(options + ": not an option of the " + c->app->get_name() + " scenario");
  } catch (const CLI::ParseError& e) {
    return usage(e.what());
  }
  const Command* c = selected();
  if (c == nullptr) return usage("no scenario given");
  try {
    return c->run();
  } catch (const UsageError& e) {
    return usage(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s %s: %s\n", program.c_str(), c->app->get_name().c_str(), e.what());
    return 2;
  }
}

Command addForwardingCommand(CLI::App& root, const std::string& name, const std::string& description,
                             int (*run)(int argc, char** argv)) {
  CLI::App* app = root.add_subcommand(name, description);
  app->prefix_command();
  app->set_help_flag();
  return {app, [app, name, run] {
            std::vector<std::string> args = {"pat-sim", name};
            for (const std::string& a : app->remaining()) args.push_back(a);
            std::vector<char*> argv;
            for (std::string& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            return run(static_cast<int>(args.size()), argv.data());
          }};
}

}  // namespace rmpwbc::sim::cli
