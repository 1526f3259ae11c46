// sin and cos of one angle together, branch-free and without a library call: the generated models take the
// sine and cosine of every joint angle on each tick, and glibc's sin/cos cost several times more.
//
// Range reduction x = k pi/2 + r with pi/2 split in two parts (Cody-Waite), |r| <= pi/4, then the Taylor series
// of sin to r^15 and cos to r^16 (truncation below 5e-17). Agrees with std::sin/std::cos to about 2e-16 absolute
// for |x| up to 1e5 rad (tested in test/model/test_model_fast_sincos.cpp). Beyond 1e8 rad (never a joint angle)
// and for NaN or infinities it falls back to std::sin/std::cos. No undefined behaviour, no allocation, no throw.
#pragma once

#include <cmath>
#include <cstdint>

namespace rmpwbc::model {

// The arithmetic, for a double or a GCC/Clang vector of doubles (Bits: the matching vector of uint64); assumes
// |x| < 1e8 in every lane. Vectors go by reference and __builtin_bit_cast stays inline: a 32-byte vector passed
// by value would change the ABI without AVX (-Wpsabi).
template <class Real, class Bits>
inline void sinCosCore(const Real& x, Real& s, Real& c) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer in the low bits
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // the first 33 bits of pi/2: k * kPio2Hi is exact
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // pi/2 - kPio2Hi
  const Real shifted = x * kTwoOverPi + kRound;
  const Bits quadrant = __builtin_bit_cast(Bits, shifted) & std::uint64_t{3};
  const Real k = shifted - kRound;
  const Real r = (x - k * kPio2Hi) - k * kPio2Lo;
  const Real r2 = r * r;
  // Horner in r^2 with the Taylor coefficients 1/n!.
  const Real sp =
      ((((((1.0 / 1307674368000.0 * -r2 + 1.0 / 6227020800.0) * -r2 + 1.0 / 39916800.0) * -r2 + 1.0 / 362880.0) *
              -r2 +
          1.0 / 5040.0) *
             -r2 +
         1.0 / 120.0) *
            -r2 +
        1.0 / 6.0);
  const Real sin_r = r - r * r2 * sp;
  const Real cp =
      (((((((1.0 / 20922789888000.0 * -r2 + 1.0 / 87178291200.0) * -r2 + 1.0 / 479001600.0) * -r2 + 1.0 / 3628800.0) *
              -r2 +
          1.0 / 40320.0) *
             -r2 +
         1.0 / 720.0) *
            -r2 +
        1.0 / 24.0) *
           -r2 +
       0.5);
  const Real cos_r = 1.0 - r2 * cp;
  // sin(k pi/2 + r), cos(k pi/2 + r) for the four quadrants, with bit operations rather than branches (joint
  // angles from random or noisy states would mispredict them): odd quadrants swap sin and cos, quadrants 2 and 3
  // negate the sine, quadrants 1 and 2 the cosine.
  const Bits swap = std::uint64_t{0} - (quadrant & std::uint64_t{1});
  const Bits sb = __builtin_bit_cast(Bits, sin_r), cb = __builtin_bit_cast(Bits, cos_r);
  const Bits a = (sb & ~swap) | (cb & swap);
  const Bits b = (cb & ~swap) | (sb & swap);
  s = __builtin_bit_cast(Real, a ^ ((quadrant & std::uint64_t{2}) << 62));
  c = __builtin_bit_cast(Real, b ^ (((quadrant + std::uint64_t{1}) & std::uint64_t{2}) << 62));
}

inline void fastSinCos(double x, double& s, double& c) {
  if (!(std::abs(x) < 1e8)) [[unlikely]] {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  sinCosCore<double, std::uint64_t>(x, s, c);
}

// SIMD lanes, one per leg, as the generated models use them.
template <int kLanes>
struct LaneTypes;
template <>
struct LaneTypes<2> {
  using Real = double __attribute__((vector_size(16)));
  using Bits = std::uint64_t __attribute__((vector_size(16)));
};
template <>
struct LaneTypes<4> {
  using Real = double __attribute__((vector_size(32)));
  using Bits = std::uint64_t __attribute__((vector_size(32)));
};
template <>
struct LaneTypes<8> {
  using Real = double __attribute__((vector_size(64)));
  using Bits = std::uint64_t __attribute__((vector_size(64)));
};

template <int kLanes>
inline void fastSinCosLanes(const typename LaneTypes<kLanes>::Real& x, typename LaneTypes<kLanes>::Real& s,
                            typename LaneTypes<kLanes>::Real& c) {
  bool in_range = true;
  for (int l = 0; l < kLanes; ++l) in_range = in_range && std::abs(x[l]) < 1e8;
  if (!in_range) [[unlikely]] {
    for (int l = 0; l < kLanes; ++l) {
      s[l] = std::sin(x[l]);
      c[l] = std::cos(x[l]);
    }
    return;
  }
  sinCosCore<typename LaneTypes<kLanes>::Real, typename LaneTypes<kLanes>::Bits>(x, s, c);
}

}  // namespace rmpwbc::model
