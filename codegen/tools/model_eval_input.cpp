#include "codegen/tools/model_eval_input.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <sstream>

#include "firmware/config/strict_number.hpp"

namespace rmpwbc::codegen {

namespace {

using nlohmann::json;

std::vector<double> jsonList(const json& j, const char* what) {
  if (!j.is_array()) throw ModelEvalInputError(std::string(what) + " must be an array of numbers");
  std::vector<double> out;
  for (const auto& x : j) {
    if (!x.is_number()) throw ModelEvalInputError(std::string(what) + " must contain numbers only");
    out.push_back(x.get<double>());
  }
  return out;
}

}  // namespace

std::string shortNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::vector<double> parseModelEvalList(std::string_view text, const char* what) {
  std::vector<double> out;
  std::string t(text);
  for (char& c : t) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(t);
  std::string tok;
  while (in >> tok) {
    std::string why;
    const std::optional<double> x = rmpwbc::config::parseStrictDouble(tok, why);  // decimal, finite, whole token
    if (!x) throw ModelEvalInputError(std::string(what) + ": malformed number '" + tok + "' (" + why + ")");
    out.push_back(*x);
  }
  return out;
}

ModelEvalRequest parseModelEvalJson(std::string_view text, const std::string& robot_from_command_line) {
  if (text.size() > kModelEvalMaxStdinBytes) throw ModelEvalInputError("stdin is larger than 1 MiB: not a state");
  json in;
  try {
    in = json::parse(text);
  } catch (const json::parse_error& e) {
    throw ModelEvalInputError(std::string("stdin is not valid JSON: ") + e.what());
  } catch (const json::out_of_range& e) {
    // A number beyond the double range ("1e3300"): valid JSON text, but not a number we can hold (found by
    // fuzzing: test/fuzz/corpus/model_eval/crash-f0519fe15f392457c9946e8e477f0a5327e02db3).
    throw ModelEvalInputError(std::string("stdin has a number outside the range of a double: ") + e.what());
  } catch (const json::exception& e) {
    throw ModelEvalInputError(std::string("stdin could not be read as JSON: ") + e.what());
  }
  if (!in.is_object()) throw ModelEvalInputError("stdin must be a JSON object {\"robot\", \"q\", \"v\"}");
  if (!in.contains("robot") || !in["robot"].is_string()) throw ModelEvalInputError("missing \"robot\" (a string)");
  ModelEvalRequest request;
  request.robot = in["robot"].get<std::string>();
  if (!robot_from_command_line.empty() && robot_from_command_line != request.robot) {
    throw ModelEvalInputError("robot given twice, differently");
  }
  if (!in.contains("q")) throw ModelEvalInputError("missing \"q\"");
  request.q = jsonList(in["q"], "q");
  if (in.contains("v")) {
    request.v = jsonList(in["v"], "v");
    request.has_v = true;
  }
  return request;
}

}  // namespace rmpwbc::codegen
