// Batch kernels of the electrochemistry cell: the equations of electrochem_equations.inc on vectors of 2 lanes
// (SSE2, every x86-64) or 4 lanes (AVX2 + FMA, chosen at run time by fastestSimdPath()), several vectors side
// by side (simd_lanes.inc). Each instruction set has its own copy of the equations in its own anonymous
// namespace (internal linkage): no function compiled for AVX2 is shared with, or can replace, baseline code.
// No Eigen here.
#include "electrochem_kernel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <immintrin.h>

namespace uam_vehicle_models {
namespace detail {
namespace {

namespace baseline {
typedef double Native __attribute__((vector_size(16)));
typedef unsigned long long U __attribute__((vector_size(16)));
typedef decltype(Native{} < Native{}) Mask;
inline Native sqrtPart(Native x) { return (Native)_mm_sqrt_pd((__m128d)x); }
inline Native maxPart(Native a, Native b) { return (Native)_mm_max_pd((__m128d)a, (__m128d)b); }
inline bool allLanesSet(Mask mask) { return _mm_movemask_pd((__m128d)mask) == 0x3; }
#include "electrochem_kernel_isa.inc"
}  // namespace baseline

#pragma GCC push_options
#pragma GCC target("avx2,fma")
namespace avx2 {
typedef double Native __attribute__((vector_size(32)));
typedef unsigned long long U __attribute__((vector_size(32)));
typedef decltype(Native{} < Native{}) Mask;
inline Native sqrtPart(Native x) { return (Native)_mm256_sqrt_pd((__m256d)x); }
inline Native maxPart(Native a, Native b) { return (Native)_mm256_max_pd((__m256d)a, (__m256d)b); }
inline bool allLanesSet(Mask mask) { return _mm256_movemask_pd((__m256d)mask) == 0xf; }
#include "electrochem_kernel_isa.inc"
}  // namespace avx2
#pragma GCC pop_options

void requireSupported(SimdPath path) {
  if (!simdPathSupported(path)) throw std::invalid_argument("electrochem kernel: AVX2 + FMA not supported by this CPU");
}

}  // namespace

bool simdPathSupported(SimdPath path) {
  return path == SimdPath::Baseline || (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"));
}

SimdPath fastestSimdPath() {
  return simdPathSupported(SimdPath::Avx2Fma) ? SimdPath::Avx2Fma : SimdPath::Baseline;
}

void electrochemStepBatch(const ElectrochemConstants& c, double* const* states, const double* current_A, double dt_s,
                          std::ptrdiff_t n, SimdPath path, double* voltage_V) {
  requireSupported(path);
  if (path == SimdPath::Avx2Fma) {
    avx2::step(c, states, current_A, dt_s, n, voltage_V);
  } else {
    baseline::step(c, states, current_A, dt_s, n, voltage_V);
  }
}

void electrochemDischargeBatch(const ElectrochemConstants& c, double* const* states, std::ptrdiff_t n,
                               const double* dt_s, const double* power_W, std::ptrdiff_t count,
                               const double* power_scale, double cutoff_V, double* voltage_V, bool* drawing,
                               SimdPath path) {
  requireSupported(path);
  if (path == SimdPath::Avx2Fma) {
    avx2::discharge(c, states, n, dt_s, power_W, count, power_scale, cutoff_V, voltage_V, drawing);
  } else {
    baseline::discharge(c, states, n, dt_s, power_W, count, power_scale, cutoff_V, voltage_V, drawing);
  }
}

void electrochemVoltageBatch(const ElectrochemConstants& c, const double* const* states, double* voltage_V,
                             std::ptrdiff_t n, SimdPath path) {
  requireSupported(path);
  if (path == SimdPath::Avx2Fma) {
    avx2::voltage(c, states, voltage_V, n);
  } else {
    baseline::voltage(c, states, voltage_V, n);
  }
}

}  // namespace detail
}  // namespace uam_vehicle_models
