// rmpwbc-codegen: reads a robot's URDF and writes its generated model header (docs/model-api.md).
//
//   rmpwbc-codegen --urdf codegen/robots/pat.urdf --struct Pat --output <build>/generated/rmpwbc/robots/pat_model.hpp
//
// Exit status 0 on success; 1 with a message naming the file, the element and the problem on bad input;
// 2 on bad command-line use. The output is written to a temporary file and renamed, so a failed run never
// leaves a half-written header behind.
#include <CLI/CLI.hpp>

#include <array>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <string_view>

#include "codegen/generator/model_emitter.hpp"
#include "codegen/urdf/robot_tree.hpp"

namespace {

int usage(const std::string& why) {
  std::cerr << "rmpwbc-codegen: " << why << "\n(run rmpwbc-codegen --help for usage)\n";
  return 2;
}

// C++20 keywords and alternative tokens: a struct named after one of them cannot compile.
constexpr std::array<std::string_view, 97> kCppKeywords = {
    "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch", "char",
    "char8_t", "char16_t", "char32_t", "class", "compl", "concept", "const", "consteval", "constexpr", "constinit",
    "const_cast", "continue", "co_await", "co_return", "co_yield", "decltype", "default", "delete", "do", "double",
    "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false", "float", "for", "friend", "goto", "if",
    "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq", "nullptr", "operator", "or",
    "or_eq", "private", "protected", "public", "register", "reinterpret_cast", "requires", "return", "short",
    "signed", "sizeof", "static", "static_assert", "static_cast", "struct", "switch", "template", "this",
    "thread_local", "throw", "true", "try", "typedef", "typeid", "typename", "union", "unsigned", "using", "virtual",
    "void", "volatile", "wchar_t", "while", "xor", "xor_eq", "final", "override", "import", "module", "NULL"};
// Namespaces the generated header names unqualified inside rmpwbc::robots: a struct of that name would hide them.
constexpr std::array<std::string_view, 5> kNamesTheHeaderUses = {"Eigen", "std", "model", "rmpwbc", "robots"};

// Empty when `s` can name the generated struct; otherwise why not.
std::string structNameProblem(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) {
    return "--struct must be a C++ identifier (a letter or _ then letters, digits, _), got '" + s + "'";
  }
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
      return "--struct must be a C++ identifier (letters, digits, _), got '" + s + "'";
    }
  }
  for (std::string_view k : kCppKeywords) {
    if (s == k) return "--struct '" + s + "' is a C++ keyword";
  }
  for (std::string_view k : kNamesTheHeaderUses) {
    if (s == k) return "--struct '" + s + "' would hide the namespace " + s + " the generated header uses";
  }
  // Reserved for the implementation: _Upper... anywhere and any name containing "__".
  if ((s[0] == '_' && s.size() > 1 && std::isupper(static_cast<unsigned char>(s[1]))) ||
      s.find("__") != std::string::npos) {
    return "--struct '" + s + "' is reserved for the C++ implementation (_X... or __)";
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("rmpwbc-codegen: reads a robot's URDF and writes its generated model header (docs/model-api.md)",
               "rmpwbc-codegen");
  app.footer("Exit 0 on success; 1 with a message naming the file, the element and the problem on bad input; 2 on "
             "bad command-line use.");
  std::string urdf, name, output;
  bool report = false, check = false;
  app.add_option("--urdf", urdf, "the robot description (a regular file, at most 16 MiB)")->required();
  CLI::Option* struct_option = app.add_option("--struct", name, "C++ name of the generated struct, e.g. Pat");
  CLI::Option* output_option = app.add_option("--output", output, "the header to write (via a temporary file)");
  app.add_flag("--report", report, "print the operation count of each generated function");
  CLI::Option* check_option = app.add_flag("--check", check, "parse and validate the URDF only");
  check_option->excludes(struct_option)->excludes(output_option);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    return usage(e.what());
  }
  if (!check && (name.empty() || output.empty())) return usage("missing --struct or --output");
  if (!check) {
    if (const std::string problem = structNameProblem(name); !problem.empty()) return usage(problem);
  }
  try {    const rmpwbc::codegen::RobotTree tree = rmpwbc::codegen::parseUrdfFile(urdf);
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
