#include "sim_host/experiments/self_collision/mc_collision_search.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "sim_host/sensors/gaussian_noise.hpp"

namespace rmpwbc::sim::mc {
namespace {

using collision::CollisionMethod;

// Ranges chosen to contain the original values and to reach what the approach speeds need: the damping can
// remove at most kd ld ln((r/ld + eps_d)/eps_d) of approach speed within r, so closing at 2-4 m/s needs kd of
// hundreds; the priority mu/eps_m spans 0.1 to 20000 kg against the feet's ~0.3 kg.
const std::vector<SearchRange> kRmpSpace = {
    {"rmp.kp", 20.0, 2e4, true},     {"rmp.lp", 0.005, 0.1, true},  {"rmp.kd", 5.0, 2000.0, true},
    {"rmp.vd", 0.02, 2.0, true},     {"rmp.mu", 0.01, 20.0, true},  {"rmp.lm", 0.005, 0.2, true},
    {"rmp.eps_d", 0.01, 1.0, true},  {"rmp.eps_m", 0.001, 0.1, true}, {"rmp.r", 0.02, 0.10, false},
};

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::string text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

Candidate make(const std::string& variant, CollisionMethod m, const MethodParams& p, const std::string& stage) {
  return Candidate{variant, m, p, stage};
}

void addCbf(std::vector<Candidate>& out, const MethodParams& base, double alpha, bool slack, double activation,
            const std::string& stage) {
  MethodParams p = base;
  p.cbf_alpha = alpha;
  p.cbf_slack.enabled = slack;
  p.cbf_activation_distance = activation;
  out.push_back(make(slack ? "cbf-slack" : "cbf", CollisionMethod::kCbf, p, stage));
}

}  // namespace

const std::vector<SearchRange>& rmpSearchSpace() { return kRmpSpace; }

void validateSearchSpec(const SearchSpec& spec) {
  const auto positive = [](const std::vector<double>& v, const char* what) {
    if (v.empty()) throw std::invalid_argument(std::string(what) + ": at least one value");
    for (double x : v)
      if (!(x > 0.0) || !std::isfinite(x)) throw std::invalid_argument(std::string(what) + ": each > 0 and finite");
  };
  positive(spec.apf_kp, "apf kp grid");
  positive(spec.apf_range, "apf range grid");
  positive(spec.cbf_alpha, "cbf alpha grid");
  positive(spec.cbf_slack_activation, "cbf activation distances");
  positive(spec.original_alpha, "original alphas");
  if (spec.rmp_samples < 1 || spec.rmp_samples > 100000) throw std::invalid_argument("rmp samples: 1 .. 100000");
  if (spec.rmp_refine_samples < 0 || spec.rmp_refine_samples > 100000)
    throw std::invalid_argument("rmp refine samples: 0 .. 100000");
}

std::vector<MethodParams> rmpDraws(const MethodParams& base, int count, std::uint64_t search_seed,
                                   std::uint64_t stream, const MethodParams* centre) {
  std::mt19937_64 rng(deriveSeed(search_seed, stream));
  std::vector<MethodParams> out;
  for (int i = 0; i < count; ++i) {
    MethodParams p = base;
    for (const SearchRange& r : kRmpSpace) {
      double lo = r.log ? std::log(r.lo) : r.lo;
      double hi = r.log ? std::log(r.hi) : r.hi;
      if (centre != nullptr) {
        // A quarter of the range wide, centred on the stage-1 choice, clipped to the range.
        const double c_raw = std::stod(methodParamText(*centre, r.key));
        const double c = r.log ? std::log(c_raw) : c_raw;
        const double half = 0.125 * (hi - lo);
        const double lo2 = std::max(lo, c - half);
        const double hi2 = std::min(hi, c + half);
        lo = lo2;
        hi = hi2;
      }
      const double u = lo + (hi - lo) * uniform01(rng);
      setMethodParam(p, r.key, text(r.log ? std::exp(u) : u), "search");
    }
    out.push_back(p);
  }
  return out;
}

std::vector<Candidate> firstStageCandidates(const SearchSpec& spec, const MethodParams& base) {
  validateSearchSpec(spec);
  std::vector<Candidate> out;
  out.push_back(make("none", CollisionMethod::kNone, base, "baseline"));
  for (double kp : spec.apf_kp)
    for (double range : spec.apf_range) {
      MethodParams p = base;
      p.apf.kp = kp;
      p.apf.range = range;
      out.push_back(make("apf", CollisionMethod::kApf, p, "grid"));
    }
  for (double a : spec.cbf_alpha) addCbf(out, base, a, false, std::numeric_limits<double>::infinity(), "coarse");
  for (double d : spec.cbf_slack_activation)
    for (double a : spec.cbf_alpha) addCbf(out, base, a, true, d, "coarse");
  for (double a : spec.original_alpha) {
    MethodParams p = paramsFromAlpha(a, base);
    p.rmp = MethodParams::defaultRmp();  // Pat's values, r 0.05
    p.rmp.kp = 2.0 * a;
    out.push_back(make("rmp", CollisionMethod::kRmp, p, "original"));
  }
  const std::vector<MethodParams> draws = rmpDraws(base, spec.rmp_samples, spec.search_seed, 1, nullptr);
  for (bool fixed : {false, true})
    for (const MethodParams& d : draws) {
      MethodParams p = d;
      p.attractor_metric_fixed_base = fixed;
      out.push_back(make(fixed ? "rmp-fixed-metric" : "rmp", CollisionMethod::kRmp, p, "random"));
    }
  return out;
}

std::vector<Candidate> secondStageCandidates(const SearchSpec& spec, const std::vector<Candidate>& best) {
  validateSearchSpec(spec);
  std::vector<Candidate> out;
  for (const Candidate& b : best) {
    if (b.method == CollisionMethod::kCbf) {
      for (int k = -3; k <= 3; ++k) {
        if (k == 0) continue;
        addCbf(out, b.params, b.params.cbf_alpha * std::exp2(k / 8.0), b.params.cbf_slack.enabled,
               b.params.cbf_activation_distance, "fine");
      }
    } else if (b.method == CollisionMethod::kRmp && spec.rmp_refine_samples > 0) {
      const std::uint64_t stream = b.params.attractor_metric_fixed_base ? 3 : 2;
      for (const MethodParams& p : rmpDraws(b.params, spec.rmp_refine_samples, spec.search_seed, stream, &b.params))
        out.push_back(make(b.variant, CollisionMethod::kRmp, p, "refine"));
    }
  }
  return out;
}

}  // namespace rmpwbc::sim::mc
