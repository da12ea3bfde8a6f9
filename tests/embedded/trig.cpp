// sinf, cosf and tanf for the firmware, in place of newlib's: theirs reduce a large argument with
// Payne-Hanek (__kernel_rem_pio2f and its 792-byte table of 2/pi, about 3 KiB of flash) for angles
// that the estimator never forms. Here the argument is reduced by the nearest multiple of pi/2 in
// three parts (within 1e-7 rad up to |x| ~ 6000 rad, 1e-6 at 1e5; beyond that, first modulo the
// float nearest 2 pi, an error that grows with |x|: 3e-3 rad at 1e5), then Taylor polynomials on
// [-pi/4, pi/4] (truncation below 1e-11; against double, within 1e-7 for |x| up to 1e4).
// Single precision throughout.

#include <cmath>

namespace {

// pi/2 = P1 + P2 + P3: P1 has 8 significant bits, P2 12, so n * P1 and n * P2 are exact.
constexpr float P1 = 0x1.92p+0f, P2 = 0x1.fb4p-12f, P3 = 0x1.4442d2p-24f;
constexpr float two_over_pi = 0.636619772f;

struct Reduced {
  float r;      // x - n pi/2, in [-pi/4, pi/4] (a little beyond, from the rounding of n)
  int quadrant;  // n mod 4
};

Reduced reduce(float x) {
  if (!(std::fabs(x) < 1e5f)) x = std::fmod(x, 6.28318531f);  // NaN and Inf stay NaN
  const float t = x * two_over_pi;
  const int k = static_cast<int>(t < 0.f ? t - 0.5f : t + 0.5f);  // the nearest integer
  const float n = static_cast<float>(k);
  const float r = ((x - n * P1) - n * P2) - n * P3;
  return {r, k & 3};
}

// sin r and cos r for |r| <= pi/4 + a little: Taylor to r^13 and r^14.
float sin_kernel(float r) {
  const float z = r * r;
  return r + r * z * (-1.f / 6 + z * (1.f / 120 + z * (-1.f / 5040 + z * (1.f / 362880 + z * (-1.f / 39916800 + z * (1.f / 6227020800.f))))));
}
float cos_kernel(float r) {
  const float z = r * r;
  return 1.f + z * (-0.5f + z * (1.f / 24 + z * (-1.f / 720 + z * (1.f / 40320 + z * (-1.f / 3628800 + z * (1.f / 479001600.f))))));
}

}  // namespace

extern "C" float sinf(float x) {
  const Reduced a = reduce(x);
  switch (a.quadrant) {
    case 0: return sin_kernel(a.r);
    case 1: return cos_kernel(a.r);
    case 2: return -sin_kernel(a.r);
    default: return -cos_kernel(a.r);
  }
}

extern "C" float cosf(float x) {
  const Reduced a = reduce(x);
  switch (a.quadrant) {
    case 0: return cos_kernel(a.r);
    case 1: return -sin_kernel(a.r);
    case 2: return -cos_kernel(a.r);
    default: return sin_kernel(a.r);
  }
}

extern "C" void sincosf(float x, float* s, float* c) {
  *s = sinf(x);
  *c = cosf(x);
}

extern "C" float tanf(float x) {
  const Reduced a = reduce(x);
  const float s = sin_kernel(a.r), c = cos_kernel(a.r);
  return (a.quadrant & 1) ? -c / s : s / c;
}

// asinf from atan2f (which is linked anyway): newlib's is another 0.5 KiB, and its wrapper sets errno.
extern "C" float asinf(float x) { return std::atan2(x, std::sqrt((1.f - x) * (1.f + x))); }
