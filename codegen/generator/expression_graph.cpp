#include "codegen/generator/expression_graph.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace rmpwbc::codegen {

namespace {
ExpressionGraph* g_current = nullptr;

std::string literal(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}
}  // namespace

ExpressionGraph::Scope::Scope(ExpressionGraph& g) : previous_(g_current) { g_current = &g; }
ExpressionGraph::Scope::~Scope() { g_current = previous_; }
ExpressionGraph& ExpressionGraph::current() {
  if (g_current == nullptr) throw std::logic_error("symbolic arithmetic outside an ExpressionGraph::Scope");
  return *g_current;
}

Sym ExpressionGraph::constant(double value) {
  if (value == 0.0) value = 0.0;  // no negative zero
  auto it = constants_.find(value);
  if (it != constants_.end()) return Sym{it->second};
  Node n;
  n.op = Op::kConstant;
  n.value = value;
  nodes_.push_back(n);
  const int id = static_cast<int>(nodes_.size()) - 1;
  constants_[value] = id;
  return Sym{id};
}

Sym ExpressionGraph::input(const std::string& text) {
  auto it = inputs_.find(text);
  if (it != inputs_.end()) return Sym{it->second};
  Node n;
  n.op = Op::kInput;
  n.text = text;
  nodes_.push_back(n);
  const int id = static_cast<int>(nodes_.size()) - 1;
  inputs_[text] = id;
  return Sym{id};
}

Sym ExpressionGraph::laneConstant(const std::vector<double>& values) {
  if (values.size() != static_cast<std::size_t>(lanes_)) throw std::logic_error("laneConstant: wrong lane count");
  bool same = true;
  for (double v : values) same = same && v == values[0];
  if (same) return constant(values[0]);
  std::vector<double> key = values;
  for (double& v : key) {
    if (v == 0.0) v = 0.0;
  }
  auto it = lane_constants_.find(key);
  if (it != lane_constants_.end()) return Sym{it->second};
  Node n;
  n.op = Op::kLaneConstant;
  n.lane_values = key;
  n.lane = true;
  nodes_.push_back(n);
  const int id = static_cast<int>(nodes_.size()) - 1;
  lane_constants_[key] = id;
  return Sym{id};
}

Sym ExpressionGraph::laneInput(const std::vector<std::string>& texts) {
  if (texts.size() != static_cast<std::size_t>(lanes_)) throw std::logic_error("laneInput: wrong lane count");
  bool same = true;
  for (const auto& t : texts) same = same && t == texts[0];
  if (same) return input(texts[0]);
  auto it = lane_inputs_.find(texts);
  if (it != lane_inputs_.end()) return Sym{it->second};
  Node n;
  n.op = Op::kLaneInput;
  n.lane_texts = texts;
  n.lane = true;
  nodes_.push_back(n);
  const int id = static_cast<int>(nodes_.size()) - 1;
  lane_inputs_[texts] = id;
  return Sym{id};
}

Sym ExpressionGraph::laneVariable(const std::string& name) {
  if (lanes_ == 1) return input(name);
  const Sym s = input(name);
  nodes_[idx(s)].lane = true;
  return s;
}

Sym ExpressionGraph::laneSum(Sym a) {
  if (!isLane(a)) return mul(a, constant(static_cast<double>(lanes_)));
  const Node& n = nodes_[idx(a)];
  if (n.op == Op::kLaneConstant) {
    double sum = 0.0;
    for (double v : n.lane_values) sum += v;
    return constant(sum);
  }
  return make(Op::kLaneSum, a.id, -1);
}

Sym ExpressionGraph::make(Op op, int a, int b) {
  const auto key = std::make_tuple(static_cast<int>(op), a, b);
  auto it = cse_.find(key);
  if (it != cse_.end()) return Sym{it->second};
  Node n;
  n.op = op;
  n.a = a;
  n.b = b;
  n.lane = op != Op::kLaneSum && ((a >= 0 && nodes_[static_cast<std::size_t>(a)].lane) ||
                                  (b >= 0 && nodes_[static_cast<std::size_t>(b)].lane));
  nodes_.push_back(n);
  const int id = static_cast<int>(nodes_.size()) - 1;
  cse_[key] = id;
  return Sym{id};
}

Sym ExpressionGraph::neg(Sym a) {
  const Node& n = nodes_[idx(a)];
  if (n.op == Op::kConstant) return constant(-n.value);
  if (n.op == Op::kLaneConstant) {
    std::vector<double> v = n.lane_values;
    for (double& x : v) x = -x;
    return laneConstant(v);
  }
  if (n.op == Op::kNeg) return Sym{n.a};
  if (n.op == Op::kSub) return make(Op::kSub, n.b, n.a);
  return make(Op::kNeg, a.id, -1);
}

Sym ExpressionGraph::add(Sym a, Sym b) {
  if (isConstant(a) && isConstant(b)) return constant(value(a) + value(b));
  if (isConstant(a, 0.0)) return b;
  if (isConstant(b, 0.0)) return a;
  if (nodes_[idx(b)].op == Op::kNeg) return sub(a, Sym{nodes_[idx(b)].a});
  if (nodes_[idx(a)].op == Op::kNeg) return sub(b, Sym{nodes_[idx(a)].a});
  if (a.id > b.id) std::swap(a, b);
  return make(Op::kAdd, a.id, b.id);
}

Sym ExpressionGraph::sub(Sym a, Sym b) {
  if (isConstant(a) && isConstant(b)) return constant(value(a) - value(b));
  if (isConstant(b, 0.0)) return a;
  if (isConstant(a, 0.0)) return neg(b);
  if (a.id == b.id) return constant(0.0);
  if (nodes_[idx(b)].op == Op::kNeg) return add(a, Sym{nodes_[idx(b)].a});
  if (nodes_[idx(a)].op == Op::kNeg) return neg(add(Sym{nodes_[idx(a)].a}, b));
  return make(Op::kSub, a.id, b.id);
}

Sym ExpressionGraph::mul(Sym a, Sym b) {
  if (isConstant(a) && isConstant(b)) return constant(value(a) * value(b));
  if (isConstant(a, 0.0) || isConstant(b, 0.0)) return constant(0.0);
  if (isConstant(a, 1.0)) return b;
  if (isConstant(b, 1.0)) return a;
  if (isConstant(a, -1.0)) return neg(b);
  if (isConstant(b, -1.0)) return neg(a);
  // Pull signs out so that x*(-y) and -(x*y) share one product.
  const bool na = nodes_[idx(a)].op == Op::kNeg || (isConstant(a) && value(a) < 0.0);
  const bool nb = nodes_[idx(b)].op == Op::kNeg || (isConstant(b) && value(b) < 0.0);
  if (na || nb) {
    const Sym pa = na ? neg(a) : a;
    const Sym pb = nb ? neg(b) : b;
    const Sym p = mul(pa, pb);
    return na != nb ? neg(p) : p;
  }
  if (a.id > b.id) std::swap(a, b);
  return make(Op::kMul, a.id, b.id);
}

Sym ExpressionGraph::div(Sym a, Sym b) {
  if (isConstant(b)) return mul(a, constant(1.0 / value(b)));
  if (isConstant(a, 0.0)) return constant(0.0);
  return make(Op::kDiv, a.id, b.id);
}

int ExpressionGraph::operationCount(const std::vector<Output>& outputs) const {
  std::vector<char> live(nodes_.size(), 0);
  for (const auto& o : outputs) live[idx(o.value)] = 1;
  int count = 0;
  for (std::size_t k = nodes_.size(); k-- > 0;) {
    if (!live[k]) continue;
    const Node& n = nodes_[k];
    if (n.op == Op::kConstant || n.op == Op::kInput || n.op == Op::kLaneConstant || n.op == Op::kLaneInput) continue;
    ++count;
    if (n.a >= 0) live[static_cast<std::size_t>(n.a)] = 1;
    if (n.b >= 0) live[static_cast<std::size_t>(n.b)] = 1;
  }
  return count;
}

std::string ExpressionGraph::emit(const std::vector<Output>& outputs, const std::string& indent,
                                  const std::string& prefix) const {
  std::vector<char> live(nodes_.size(), 0);
  for (const auto& o : outputs) live[idx(o.value)] = 1;
  for (std::size_t k = nodes_.size(); k-- > 0;) {
    if (!live[k]) continue;
    const Node& n = nodes_[k];
    if (n.a >= 0) live[static_cast<std::size_t>(n.a)] = 1;
    if (n.b >= 0) live[static_cast<std::size_t>(n.b)] = 1;
  }
  auto ref = [&](int id) -> std::string {
    const Node& n = nodes_[static_cast<std::size_t>(id)];
    if (n.op == Op::kConstant) return n.value < 0.0 ? "(" + literal(n.value) + ")" : literal(n.value);
    if (n.op == Op::kInput) return n.text;
    return prefix + std::to_string(id);
  };
  // Emission order: depth first from each output in turn, so every temporary is computed just before its first
  // use. Straight-line code is register-allocated in source order; short live ranges avoid spills.
  std::ostringstream s;
  auto emitNode = [&](std::size_t k) {
    const Node& n = nodes_[k];
    std::string rhs;
    switch (n.op) {
      case Op::kConstant:
      case Op::kInput:
        return;
      case Op::kLaneConstant:
        rhs = "Lanes{";
        for (std::size_t l = 0; l < n.lane_values.size(); ++l) rhs += (l ? ", " : "") + literal(n.lane_values[l]);
        rhs += "}";
        break;
      case Op::kLaneInput:
        rhs = "Lanes{";
        for (std::size_t l = 0; l < n.lane_texts.size(); ++l) rhs += (l ? ", " : "") + n.lane_texts[l];
        rhs += "}";
        break;
      case Op::kLaneSum: {
        // Pairwise, so four lanes cost two dependent additions.
        std::vector<std::string> terms;
        for (int l = 0; l < lanes_; ++l) terms.push_back(ref(n.a) + "[" + std::to_string(l) + "]");
        while (terms.size() > 1) {
          std::vector<std::string> next;
          for (std::size_t t = 0; t + 1 < terms.size(); t += 2) next.push_back("(" + terms[t] + " + " + terms[t + 1] + ")");
          if (terms.size() % 2 == 1) next.push_back(terms.back());
          terms = next;
        }
        rhs = terms[0];
        break;
      }
      case Op::kAdd: rhs = ref(n.a) + " + " + ref(n.b); break;
      case Op::kSub: rhs = ref(n.a) + " - " + ref(n.b); break;
      case Op::kMul: rhs = ref(n.a) + " * " + ref(n.b); break;
      case Op::kDiv: rhs = ref(n.a) + " / " + ref(n.b); break;
      case Op::kNeg: rhs = "-" + ref(n.a); break;
    }
    s << indent << (n.lane ? "const Lanes " : "const double ") << prefix << k << " = " << rhs << ";\n";
  };
  auto emitOutput = [&](const Output& o) {
    const bool lane = nodes_[idx(o.value)].lane;
    if (lane && o.dests.size() != static_cast<std::size_t>(lanes_)) {
      throw std::logic_error("a lane value needs one destination per lane: " + o.dests.at(0));
    }
    for (std::size_t l = 0; l < o.dests.size(); ++l) {
      s << indent << o.dests[l] << " = " << ref(o.value.id) << (lane ? "[" + std::to_string(l) + "]" : "") << ";\n";
    }
  };
  {
    std::vector<char> done(nodes_.size(), 0);
    std::vector<std::pair<std::size_t, int>> stack;
    for (const auto& o : outputs) {
      stack.emplace_back(idx(o.value), 0);
      while (!stack.empty()) {
        auto& [k, state] = stack.back();
        if (done[k]) {
          stack.pop_back();
          continue;
        }
        const Node& n = nodes_[k];
        if (state == 0) {
          state = 1;
          if (n.a >= 0 && !done[static_cast<std::size_t>(n.a)]) stack.emplace_back(static_cast<std::size_t>(n.a), 0);
          continue;
        }
        if (state == 1) {
          state = 2;
          if (n.b >= 0 && !done[static_cast<std::size_t>(n.b)]) stack.emplace_back(static_cast<std::size_t>(n.b), 0);
          continue;
        }
        done[k] = 1;
        emitNode(k);
        stack.pop_back();
      }
      // Each output is stored as soon as it is known, so no value stays live to the end.
      emitOutput(o);
    }
  }
  return s.str();
}

Sym operator+(Sym a, Sym b) { return ExpressionGraph::current().add(a, b); }
Sym operator-(Sym a, Sym b) { return ExpressionGraph::current().sub(a, b); }
Sym operator*(Sym a, Sym b) { return ExpressionGraph::current().mul(a, b); }
Sym operator/(Sym a, Sym b) { return ExpressionGraph::current().div(a, b); }
Sym operator-(Sym a) { return ExpressionGraph::current().neg(a); }
Sym operator*(double a, Sym b) { return sym(a) * b; }
Sym operator*(Sym a, double b) { return a * sym(b); }
Sym operator+(Sym a, double b) { return a + sym(b); }
Sym& operator+=(Sym& a, Sym b) { return a = a + b; }
Sym& operator-=(Sym& a, Sym b) { return a = a - b; }
Sym sym(double v) { return ExpressionGraph::current().constant(v); }
Sym input(const std::string& e) { return ExpressionGraph::current().input(e); }
Sym laneConstant(const std::vector<double>& v) { return ExpressionGraph::current().laneConstant(v); }
Sym laneInput(const std::vector<std::string>& e) { return ExpressionGraph::current().laneInput(e); }
Sym laneSum(Sym a) { return ExpressionGraph::current().laneSum(a); }
Sym laneVariable(const std::string& n) { return ExpressionGraph::current().laneVariable(n); }

SVec3 svec(double x, double y, double z) { return {sym(x), sym(y), sym(z)}; }
SVec3 zeroVec() { return svec(0, 0, 0); }
SMat3 identityMat() {
  const double i[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  return constantMat(i);
}
SMat3 constantMat(const double* r) {
  SMat3 m;
  for (int k = 0; k < 9; ++k) m[static_cast<std::size_t>(k)] = sym(r[k]);
  return m;
}
SVec3 operator+(const SVec3& a, const SVec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
SVec3 operator-(const SVec3& a, const SVec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
SVec3 operator*(Sym s, const SVec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
SVec3 cross(const SVec3& a, const SVec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Sym dot(const SVec3& a, const SVec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
SVec3 mul(const SMat3& m, const SVec3& v) {
  SVec3 r;
  for (std::size_t i = 0; i < 3; ++i) r[i] = m[3 * i] * v[0] + m[3 * i + 1] * v[1] + m[3 * i + 2] * v[2];
  return r;
}
SVec3 mulT(const SMat3& m, const SVec3& v) {
  SVec3 r;
  for (std::size_t i = 0; i < 3; ++i) r[i] = m[i] * v[0] + m[3 + i] * v[1] + m[6 + i] * v[2];
  return r;
}
SMat3 mul(const SMat3& a, const SMat3& b) {
  SMat3 r;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    }
  }
  return r;
}
SMat3 add(const SMat3& a, const SMat3& b) {
  SMat3 r;
  for (std::size_t k = 0; k < 9; ++k) r[k] = a[k] + b[k];
  return r;
}
SMat3 transpose(const SMat3& a) {
  SMat3 r;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) r[3 * i + j] = a[3 * j + i];
  }
  return r;
}
SVec3 column(const SMat3& m, int c) {
  const auto k = static_cast<std::size_t>(c);
  return {m[k], m[3 + k], m[6 + k]};
}

}  // namespace rmpwbc::codegen
