// Batch kernels of the electrochemistry cell: the equations of electrochem_equations.inc on 2 lanes (SSE2,
// every x86-64) and on 4 lanes (AVX2 + FMA, chosen at run time by fastestSimdPath()). Each instruction set
// has its own copy of the equations in its own anonymous namespace (internal linkage): no function
// compiled for AVX2 is shared with, or can replace, baseline code. No Eigen here.
#include "electrochem_kernel.h"

#include <cmath>
#include <stdexcept>

#include <immintrin.h>

namespace uam_vehicle_models {
namespace detail {
namespace {

namespace baseline {
typedef double V __attribute__((vector_size(16)));
typedef unsigned long long U __attribute__((vector_size(16)));
inline V sqrtOf(V x) { return (V)_mm_sqrt_pd((__m128d)x); }
inline V loadOf(const double* p) { return (V)_mm_loadu_pd(p); }
inline void storeOf(double* p, V x) { _mm_storeu_pd(p, (__m128d)x); }
inline V powOf(V x, double exponent);
inline V logOf(V x);
#include "electrochem_equations.inc"
inline V powOf(V x, double exponent) { return exponent == 0.5 ? sqrtOf(x) : powPerLane(x, exponent); }
inline V logOf(V x) { return logLanes<V, U>(x); }

void step(const ElectrochemConstants& c, double* const* s, const double* i, double dt, std::ptrdiff_t n, double* v) {
  stepCells<V>(c, s, i, dt, n, v);
}
void voltage(const ElectrochemConstants& c, const double* const* s, double* v, std::ptrdiff_t n) {
  voltageCells<V>(c, s, v, n);
}
}  // namespace baseline

#pragma GCC push_options
#pragma GCC target("avx2,fma")
namespace avx2 {
typedef double V __attribute__((vector_size(32)));
typedef unsigned long long U __attribute__((vector_size(32)));
inline V sqrtOf(V x) { return (V)_mm256_sqrt_pd((__m256d)x); }
inline V loadOf(const double* p) { return (V)_mm256_loadu_pd(p); }
inline void storeOf(double* p, V x) { _mm256_storeu_pd(p, (__m256d)x); }
inline V powOf(V x, double exponent);
inline V logOf(V x);
#include "electrochem_equations.inc"
inline V powOf(V x, double exponent) { return exponent == 0.5 ? sqrtOf(x) : powPerLane(x, exponent); }
inline V logOf(V x) { return logLanes<V, U>(x); }

void step(const ElectrochemConstants& c, double* const* s, const double* i, double dt, std::ptrdiff_t n, double* v) {
  stepCells<V>(c, s, i, dt, n, v);
}
void voltage(const ElectrochemConstants& c, const double* const* s, double* v, std::ptrdiff_t n) {
  voltageCells<V>(c, s, v, n);
}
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
