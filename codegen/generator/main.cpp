// rmpwbc-codegen: reads a robot's URDF and writes its generated model header (docs/model-api.md).
//
//   rmpwbc-codegen --urdf codegen/robots/pat.urdf --struct Pat --output <build>/generated/rmpwbc/robots/pat_model.hpp
//
// Exit status 0 on success; 1 with a message naming the file, the element and the problem on bad input;
// 2 on bad command-line use. The output is written to a temporary file and renamed, so a failed run never
// leaves a half-written header behind.
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "codegen/generator/model_emitter.hpp"
#include "codegen/urdf/robot_tree.hpp"

namespace {

int usage(const char* why) {
  std::cerr << "rmpwbc-codegen: " << why << "\n"
            << "usage: rmpwbc-codegen --urdf <robot.urdf> --struct <CppName> --output <header.hpp> [--report]\n"
            << "       rmpwbc-codegen --urdf <robot.urdf> --check     (parse and validate only)\n";
  return 2;
}

bool validIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string urdf, name, output;
  bool report = false, check = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& into) {
      if (i + 1 >= argc) return false;
      into = argv[++i];
      return true;
    };
    if (a == "--urdf") {
      if (!value(urdf)) return usage("--urdf needs a file");
    } else if (a == "--struct") {
      if (!value(name)) return usage("--struct needs a name");
    } else if (a == "--output") {
      if (!value(output)) return usage("--output needs a file");
    } else if (a == "--report") {
      report = true;
    } else if (a == "--check") {
      check = true;
    } else if (a == "--help" || a == "-h") {
      usage("help");
      return 0;
    } else {
      return usage(("unknown argument '" + a + "'").c_str());
    }
  }
  if (urdf.empty()) return usage("missing --urdf");
  if (!check && (name.empty() || output.empty())) return usage("missing --struct or --output");
  if (!check && !validIdentifier(name)) return usage("--struct must be a C++ identifier");
  try {
    const rmpwbc::codegen::RobotTree tree = rmpwbc::codegen::parseUrdfFile(urdf);
    if (check) {
      std::cout << urdf << ": ok, " << tree.bodies.size() << " bodies, " << tree.frames.size() << " frames, "
                << tree.capsules.size() << " capsules, " << tree.foot_frames.size() << " feet, total mass "
                << tree.total_mass << " kg\n";
      return 0;
    }
    rmpwbc::codegen::EmitReport rep;
    const std::string header = rmpwbc::codegen::emitModelHeader(tree, name, &rep);
    const std::string tmp = output + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) {
        std::cerr << "rmpwbc-codegen: " << output << ": cannot write\n";
        return 1;
      }
      out << header;
      if (!out.flush()) {
        std::cerr << "rmpwbc-codegen: " << output << ": write failed\n";
        return 1;
      }
    }
    if (std::rename(tmp.c_str(), output.c_str()) != 0) {
      std::cerr << "rmpwbc-codegen: " << output << ": cannot rename the temporary file\n";
      return 1;
    }
    if (report) {
      std::cout << "rmpwbc-codegen: " << output << " (" << name << ")\n";
      for (const auto& [function, ops] : rep.operations) std::cout << "  " << function << ": " << ops << " operations\n";
    }
  } catch (const rmpwbc::codegen::UrdfError& e) {
    std::cerr << "rmpwbc-codegen: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rmpwbc-codegen: error: " << urdf << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
