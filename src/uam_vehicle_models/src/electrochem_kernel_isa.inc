// The kernels of one instruction set (included once per ISA namespace of electrochem_kernel.cpp, after its
// Native / U / Mask types and its sqrtPart, maxPart and allLanesSet): the one-step kernel with two vectors
// side by side, the blocked discharge with four, and their entry points.
namespace steps {  // one step of every cell (states loaded and stored each step): two vectors side by side
constexpr int kInterleaved = 2;
#include "simd_lanes.inc"
#include "electrochem_equations.inc"
}  // namespace steps
namespace blocks {  // a block of cells through every step (states kept in between): four vectors side by side
constexpr int kInterleaved = 4;
#include "simd_lanes.inc"
#include "electrochem_equations.inc"
}  // namespace blocks

void step(const ElectrochemConstants& c, double* const* s, const double* i, double dt, std::ptrdiff_t n, double* v) {
  steps::stepCells<steps::V>(c, s, i, dt, n, v);
}
void voltage(const ElectrochemConstants& c, const double* const* s, double* v, std::ptrdiff_t n) {
  steps::voltageCells<steps::V>(c, s, v, n);
}
void discharge(const ElectrochemConstants& c, double* const* s, std::ptrdiff_t n, const double* dt, const double* power,
               std::ptrdiff_t count, const double* scale, double cutoff, double* v, bool* drawing) {
  blocks::dischargeCells<blocks::V>(c, s, n, dt, power, count, scale, cutoff, v, drawing);
}
