// Lumped electrochemistry cell equations (Daigle & Kulkarni 2013; docs/battery.md), written once for a
// lane type V: double (one cell) or Lanes of GCC vectors of doubles (SIMD lanes of cells, simd_lanes.inc).
// Included inside an anonymous namespace; the includer declares, before including, for its V:
//   V sqrtOf(V), V logOf(V), V powOf(V, double), V loadOf(const double*), void storeOf(double*, V)
// and has included electrochem_kernel.h, <algorithm> and <cmath>. This file includes nothing: under a
// "#pragma GCC target" region every function defined here belongs to that region's instruction set.

/// Per lane: @p if_true where @p mask is set, else @p if_false (bool and GCC vector masks; Lanes overload it).
template <class Mask, class V>
inline V select(Mask mask, V if_true, V if_false) {
  return mask ? if_true : if_false;
}

template <class V>
inline V splat(double value) {
  return V{} + value;
}

/// max(x, 0) with std::max's NaN behaviour (a NaN stays NaN).
template <class V>
inline V nonNegative(V x) {
  const V zero = splat<V>(0.0);
  return select(x < zero, zero, x);
}

template <class V>
inline V absOf(V x) {
  return select(x < splat<V>(0.0), V(-x), x);
}

/// asinh(z) = sign(z) ln(|z| + sqrt(z^2 + 1)) (odd symmetry keeps the logarithm's argument >= 1).
template <class V>
inline V asinhOf(V z) {
  const V a = absOf(z);
  const V magnitude = logOf(V(a + sqrtOf(V(a * a + 1.0))));
  return select(z < splat<V>(0.0), V(-magnitude), magnitude);
}

/// sum_m b_m y^m, m = 0..degree (Horner).
template <class V>
inline V horner(const std::array<double, 14>& b, int degree, V y) {
  V sum = splat<V>(b[degree]);
  for (int m = degree - 1; m >= 0; --m) sum = sum * y + b[m];
  return sum;
}

/// 1 / t_D [1/s] and 1 / q_S,max [1/C] of the cell(s) in lanes s, both from one division 1 / (t_D q_S,max).
template <class V>
struct SurfaceReciprocals {
  V inv_t_diffusion, inv_q_surface_max;
};

template <class V>
inline SurfaceReciprocals<V> surfaceReciprocals(const ElectrochemConstants& c, const V* s) {
  const V q_surface_max = s[qMobile] * c.surface_share;
  const V inv_product = 1.0 / (s[tDiffusion] * q_surface_max);
  return {V(q_surface_max * inv_product), V(s[tDiffusion] * inv_product)};
}

/// Terminal voltage [V] of the cell(s) in lanes s[0..kElectrochemStates), whose 1 / q_S,max is
/// @p inv_q_surface_max (surfaceReciprocals()).
template <class V>
__attribute__((always_inline)) inline V electrochemVoltage(const ElectrochemConstants& c, const V* s,
                                                           V inv_q_surface_max) {
  const V x_n = s[qnS] * inv_q_surface_max;
  const V x_p = s[qpS] * inv_q_surface_max;
  const V thermal = s[tb] * c.thermal_V_per_K;
  // V_ep - V_en with the two Nernst terms in one logarithm: ln((1 - x_p) x_n / (x_p (1 - x_n))).
  const V nernst = thermal * logOf(V(((1.0 - x_p) * x_n) / (x_p * (1.0 - x_n))));
  return c.U0_V + nernst + horner(c.rk_p, c.rk_p_degree, V(2.0 * x_p - 1.0)) -
         horner(c.rk_n, c.rk_n_degree, V(2.0 * x_n - 1.0)) - s[Vo] - s[Vsn] - s[Vsp];
}

/// Terminal voltage [V] of the cell(s) in lanes s[0..kElectrochemStates).
template <class V>
__attribute__((always_inline)) inline V electrochemVoltage(const ElectrochemConstants& c, const V* s) {
  return electrochemVoltage(c, s, surfaceReciprocals(c, s).inv_q_surface_max);
}

/// Butler-Volmer surface overpotential terms asinh(i / (2 S_n j_0,n)) and asinh(i / (2 S_p j_0,p)),
/// j_0 = k (x (1 - x))^alpha, of the surface mole fractions @p x_n, @p x_p at current @p i [A].
template <class V>
__attribute__((always_inline)) inline void butlerVolmerAsinh(const ElectrochemConstants& c, V x_n, V x_p, V i,
                                                             V& asinh_n, V& asinh_p) {
  const V product_n = (1.0 - x_n) * x_n;
  const V product_p = (1.0 - x_p) * x_p;
  if (c.alpha != 0.5) {
    // Both 1 / (x (1 - x))^alpha from one division.
    const V j_n = powOf(product_n, c.alpha);
    const V j_p = powOf(product_p, c.alpha);
    const V i_per_j_n_j_p = i / (j_n * j_p);
    asinh_n = asinhOf(V((c.asinh_n_per_A * j_p) * i_per_j_n_j_p));
    asinh_p = asinhOf(V((c.asinh_p_per_A * j_n) * i_per_j_n_j_p));
    return;
  }
  // alpha = 1/2, z = a |i| / sqrt(P), P = x (1 - x): |z| + sqrt(z^2 + 1) = (a |i| + sqrt(a^2 i^2 + P)) / sqrt(P),
  // so asinh(|z|) = ln(w) / 2 with w = (a |i| + sqrt(a^2 i^2 + P))^2 / P; both 1 / P from one division.
  const V magnitude = absOf(i);
  const V a_n = c.asinh_n_per_A * magnitude;
  const V a_p = c.asinh_p_per_A * magnitude;
  const V root_n = a_n + sqrtOf(V(a_n * a_n + product_n));
  const V root_p = a_p + sqrtOf(V(a_p * a_p + product_p));
  const V inv_products = 1.0 / (product_n * product_p);
  const V ln_w_n = logOf(V((root_n * root_n) * (product_p * inv_products)));
  const V ln_w_p = logOf(V((root_p * root_p) * (product_n * inv_products)));
  const auto charging = i < splat<V>(0.0);
  asinh_n = select(charging, V(-0.5 * ln_w_n), V(0.5 * ln_w_n));
  asinh_p = select(charging, V(-0.5 * ln_w_p), V(0.5 * ln_w_p));
}

/// One explicit Euler step of @p dt [s] at current @p i [A] of the cell(s) in lanes s[0..kElectrochemStates).
/// Returns 1 / q_S,max of the state before the step (also that of the state after it without ageing).
template <class V>
__attribute__((always_inline)) inline V electrochemStep(const ElectrochemConstants& c, V* s, V i, double dt) {
  const SurfaceReciprocals<V> reciprocals = surfaceReciprocals(c, s);
  const V qdot_n = (s[qnB] * c.inv_vol_b - s[qnS] * c.inv_vol_s) * reciprocals.inv_t_diffusion;
  const V qdot_p = (s[qpB] * c.inv_vol_b - s[qpS] * c.inv_vol_s) * reciprocals.inv_t_diffusion;
  const V x_n = s[qnS] * reciprocals.inv_q_surface_max;
  const V x_p = s[qpS] * reciprocals.inv_q_surface_max;
  const V v_part = s[tb] * c.surface_V_per_K;
  V asinh_n, asinh_p;
  butlerVolmerAsinh(c, x_n, x_p, i, asinh_n, asinh_p);
  const V d_vsn = (v_part * asinh_n - s[Vsn]) * c.inv_t_sn;
  const V d_vsp = (v_part * asinh_p - s[Vsp]) * c.inv_t_sp;
  const V d_vo = (i * s[Ro] - s[Vo]) * c.inv_t_o;
  const V d_tb = (s[Vo] + s[Vsn] + s[Vsp]) * i * c.heating_K_per_J + (c.t_b0_K - s[tb]) * c.inv_tau;

  s[qnB] = nonNegative(V(s[qnB] - dt * qdot_n));
  s[qnS] = nonNegative(V(s[qnS] + dt * (qdot_n - i)));
  s[qpB] = nonNegative(V(s[qpB] - dt * qdot_p));
  s[qpS] = nonNegative(V(s[qpS] + dt * (qdot_p + i)));
  s[Vo] = s[Vo] + dt * d_vo;
  s[Vsn] = s[Vsn] + dt * d_vsn;
  s[Vsp] = s[Vsp] + dt * d_vsp;
  s[tb] = nonNegative(V(s[tb] + dt * d_tb));
  if (c.aging) {
    const V throughput = dt * absOf(i);
    s[qMobile] = nonNegative(V(s[qMobile] + c.w_q * throughput));
    s[tDiffusion] = nonNegative(V(s[tDiffusion] + c.w_d * throughput));
    s[Ro] = nonNegative(V(s[Ro] + c.w_r * throughput));
  }
  return reciprocals.inv_q_surface_max;
}

/// Cells [first, first + lanes) of arrays[j] into the lanes of out[j]; lanes past @p n repeat cell n - 1.
template <class V>
inline void loadLanes(const double* const* arrays, int count, std::ptrdiff_t first, std::ptrdiff_t n, V* out) {
  constexpr int kLanes = sizeof(V) / sizeof(double);
  for (int j = 0; j < count; ++j) {
    if (first + kLanes <= n) {
      out[j] = loadOf(arrays[j] + first);
    } else {
      double padded[kLanes];
      for (int k = 0; k < kLanes; ++k) padded[k] = arrays[j][std::min(first + k, n - 1)];
      out[j] = loadOf(padded);
    }
  }
}

/// The lanes of in[j] that are cells (index < n) back into arrays[j].
template <class V>
inline void storeLanes(const V* in, int count, std::ptrdiff_t first, std::ptrdiff_t n, double* const* arrays) {
  constexpr int kLanes = sizeof(V) / sizeof(double);
  for (int j = 0; j < count; ++j) {
    if (first + kLanes <= n) {
      storeOf(arrays[j] + first, in[j]);
    } else {
      double padded[kLanes];
      storeOf(padded, in[j]);
      std::copy(padded, padded + (n - first), arrays[j] + first);
    }
  }
}

/// One step of cells [0, n); with @p voltage_V (not null) the voltages after it in the same pass.
template <class V>
inline void stepCells(const ElectrochemConstants& c, double* const* states, const double* current_A, double dt,
                      std::ptrdiff_t n, double* voltage_V) {
  constexpr int kLanes = sizeof(V) / sizeof(double);
  V lanes[kElectrochemStates] = {};
  V current[1] = {};
  for (std::ptrdiff_t first = 0; first < n; first += kLanes) {
    loadLanes(states, kElectrochemStates, first, n, lanes);
    loadLanes(&current_A, 1, first, n, current);
    const V inv_q_surface_max = electrochemStep(c, lanes, current[0], dt);
    storeLanes(lanes, kElectrochemStates, first, n, states);
    if (voltage_V != nullptr) {
      // Without ageing q_Mobile and t_D stay: the step's 1 / q_S,max is that of the new state.
      const V v[1] = {c.aging ? electrochemVoltage(c, lanes) : electrochemVoltage(c, lanes, inv_q_surface_max)};
      storeLanes(v, 1, first, n, &voltage_V);
    }
  }
}

/// CellModel::dischargeBatchAtPower() of cells [0, n), one block of lanes at a time through all @p count steps
/// (the block's states stay in registers and the stack between the steps).
template <class V>
inline void dischargeCells(const ElectrochemConstants& c, double* const* states, std::ptrdiff_t n, const double* dt,
                           const double* power_W, std::ptrdiff_t count, const double* power_scale, double cutoff_V,
                           double* voltage_V, bool* drawing) {
  constexpr int kLanes = sizeof(V) / sizeof(double);
  const V zero = splat<V>(0.0), cutoff = splat<V>(cutoff_V);
  V lanes[kElectrochemStates] = {};
  V block[3] = {};  // voltage [V], power scale, drawing (1 or 0)
  double drawing_lanes[kLanes];
  const double* const block_arrays[2] = {voltage_V, power_scale};
  for (std::ptrdiff_t first = 0; first < n; first += kLanes) {
    for (int k = 0; k < kLanes; ++k) drawing_lanes[k] = drawing[std::min(first + k, n - 1)] ? 1.0 : 0.0;
    loadLanes(states, kElectrochemStates, first, n, lanes);
    loadLanes(block_arrays, 2, first, n, block);
    block[2] = loadOf(drawing_lanes);
    V& v = block[0];
    V& active = block[2];
    for (std::ptrdiff_t m = 0; m < count; ++m) {
      const V current = select(zero < active, V((power_W[m] * block[1]) / v), zero);
      const V inv_q_surface_max = electrochemStep(c, lanes, current, dt[m]);
      v = c.aging ? electrochemVoltage(c, lanes) : electrochemVoltage(c, lanes, inv_q_surface_max);
      active = select(v >= cutoff, active, zero);
    }
    storeLanes(lanes, kElectrochemStates, first, n, states);
    storeLanes(block, 1, first, n, &voltage_V);
    storeOf(drawing_lanes, active);
    for (int k = 0; first + k < n && k < kLanes; ++k) drawing[first + k] = drawing_lanes[k] != 0.0;
  }
}

template <class V>
inline void voltageCells(const ElectrochemConstants& c, const double* const* states, double* voltage_V,
                         std::ptrdiff_t n) {
  constexpr int kLanes = sizeof(V) / sizeof(double);
  V lanes[kElectrochemStates] = {};
  for (std::ptrdiff_t first = 0; first < n; first += kLanes) {
    loadLanes(states, kElectrochemStates, first, n, lanes);
    const V v[1] = {electrochemVoltage(c, lanes)};
    storeLanes(v, 1, first, n, &voltage_V);
  }
}
