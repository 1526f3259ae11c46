// A tiny scalar expression graph used to trace the rigid-body algorithms with every robot constant known.
//
// The generator runs the recursions once on symbolic scalars (`Sym`): operations on constants are folded, zeros
// and ones vanish, identical subexpressions are shared. What remains is emitted as straight-line C++, so the
// generated model pays only for the arithmetic this particular robot needs.
#pragma once

#include <array>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace rmpwbc::codegen {

class ExpressionGraph;

// A handle on a node of the current graph (see ExpressionGraph::Scope).
struct Sym {
  int id = -1;
};

class ExpressionGraph {
 public:
  enum class Op { kConstant, kInput, kAdd, kSub, kMul, kNeg, kDiv, kLaneConstant, kLaneInput, kLaneSum };
  struct Node {
    Op op = Op::kConstant;
    int a = -1, b = -1;
    double value = 0.0;                // kConstant
    std::string text;                  // kInput: the C++ expression it reads
    std::vector<double> lane_values;   // kLaneConstant
    std::vector<std::string> lane_texts;  // kLaneInput
    bool lane = false;                 // a vector of `lanes()` values, one per leg
  };

  // Lanes: the generator traces isomorphic legs together, one SIMD lane per leg (see model_emitter.cpp).
  explicit ExpressionGraph(int lanes = 1) : lanes_(lanes) {}
  [[nodiscard]] int lanes() const { return lanes_; }

  Sym constant(double value);
  Sym input(const std::string& cxx_expression);
  // One value per lane; folds to a plain constant/input when all lanes agree.
  Sym laneConstant(const std::vector<double>& values);
  Sym laneInput(const std::vector<std::string>& cxx_expressions);
  // A variable of the emitted code that already holds all lanes (a plain input when lanes() == 1).
  Sym laneVariable(const std::string& name);
  // The sum over the lanes (a scalar); of a scalar a, lanes() * a.
  Sym laneSum(Sym a);
  [[nodiscard]] bool isLane(Sym s) const { return nodes_[idx(s)].lane; }
  Sym add(Sym a, Sym b);
  Sym sub(Sym a, Sym b);
  Sym mul(Sym a, Sym b);
  Sym div(Sym a, Sym b);
  Sym neg(Sym a);

  [[nodiscard]] bool isConstant(Sym s) const { return nodes_[idx(s)].op == Op::kConstant; }
  [[nodiscard]] bool isConstant(Sym s, double v) const { return isConstant(s) && nodes_[idx(s)].value == v; }
  [[nodiscard]] double value(Sym s) const { return nodes_[idx(s)].value; }
  [[nodiscard]] const std::vector<Node>& nodes() const { return nodes_; }

  // An output: one destination per lane for a lane value (a scalar value is written to every destination), or
  // a single destination for a scalar.
  struct Output {
    std::vector<std::string> dests;
    Sym value;
  };
  // Straight-line C++ assigning every output; only nodes outputs depend on are emitted. Lane temporaries have
  // the type `Lanes` (a GCC/Clang vector of lanes() doubles). `indent` prefixes each line.
  [[nodiscard]] std::string emit(const std::vector<Output>& outputs, const std::string& indent,
                                 const std::string& prefix = "t") const;
  // Number of arithmetic operations (a lane operation counts once) the outputs need, for reports.
  [[nodiscard]] int operationCount(const std::vector<Output>& outputs) const;

  // The graph symbolic arithmetic operators use; one at a time.
  class Scope {
   public:
    explicit Scope(ExpressionGraph& g);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    ExpressionGraph* previous_;
  };
  static ExpressionGraph& current();

 private:
  static std::size_t idx(Sym s) { return static_cast<std::size_t>(s.id); }
  Sym make(Op op, int a, int b);
  std::vector<Node> nodes_;
  std::map<std::tuple<int, int, int>, int> cse_;
  std::map<std::string, int> inputs_;
  std::map<double, int> constants_;  // keyed by value; -0.0 folded to 0.0
  std::map<std::vector<double>, int> lane_constants_;
  std::map<std::vector<std::string>, int> lane_inputs_;
  int lanes_ = 1;
};

Sym operator+(Sym a, Sym b);
Sym operator-(Sym a, Sym b);
Sym operator*(Sym a, Sym b);
Sym operator/(Sym a, Sym b);
Sym operator-(Sym a);
Sym operator*(double a, Sym b);
Sym operator*(Sym a, double b);
Sym operator+(Sym a, double b);
Sym& operator+=(Sym& a, Sym b);
Sym& operator-=(Sym& a, Sym b);
Sym sym(double v);
Sym input(const std::string& cxx_expression);
Sym laneConstant(const std::vector<double>& values);
Sym laneInput(const std::vector<std::string>& cxx_expressions);
Sym laneSum(Sym a);
Sym laneVariable(const std::string& name);

// Small fixed-size symbolic linear algebra (row-major 3x3).
using SVec3 = std::array<Sym, 3>;
using SMat3 = std::array<Sym, 9>;
SVec3 svec(double x, double y, double z);
SVec3 zeroVec();
SMat3 identityMat();
SMat3 constantMat(const double* row_major);
SVec3 operator+(const SVec3& a, const SVec3& b);
SVec3 operator-(const SVec3& a, const SVec3& b);
SVec3 operator*(Sym s, const SVec3& a);
SVec3 cross(const SVec3& a, const SVec3& b);
Sym dot(const SVec3& a, const SVec3& b);
SVec3 mul(const SMat3& m, const SVec3& v);   // m v
SVec3 mulT(const SMat3& m, const SVec3& v);  // m^T v
SMat3 mul(const SMat3& a, const SMat3& b);
SMat3 add(const SMat3& a, const SMat3& b);
SMat3 transpose(const SMat3& a);
SVec3 column(const SMat3& m, int c);

}  // namespace rmpwbc::codegen
