// The lane type V of the electrochemistry equations (electrochem_equations.inc) for one instruction set:
// Lanes<Native, kInterleaved>, kInterleaved native SIMD vectors of doubles handled as one. Every operation is
// issued for the parts side by side, so independent dependency chains (cells) overlap in the out-of-order
// core instead of one long chain of divisions, square roots and logarithms per step. Included inside an
// anonymous namespace of electrochem_kernel.cpp, once per instruction set, after the includer defines
// Native (GCC vector of doubles), U (unsigned 64-bit lanes of its width), kInterleaved,
// Native sqrtPart(Native), Native maxPart(Native a, Native b) (the max instruction: a > b ? a : b) and
// bool allLanesSet(mask of Native); includes nothing (see electrochem_equations.inc).

template <class Native, int K>
struct Lanes {
  Native part[K];
};

/// Part @p k of a Lanes value; a double (a constant of the equations) is the same for every part.
template <class Native, int K>
inline const Native& partOf(const Lanes<Native, K>& x, int k) { return x.part[k]; }
inline double partOf(double x, int) { return x; }

/// f applied to part k of every argument, for k = 0..K-1 (f: a function of this instruction set; no lambdas,
/// which "#pragma GCC target" does not reach).
template <int K, class F, class... Args>
inline auto eachPart(F f, const Args&... args) {
  Lanes<decltype(f(partOf(args, 0)...)), K> out;
  for (int k = 0; k < K; ++k) out.part[k] = f(partOf(args, k)...);
  return out;
}

#define UAM_LANES_BINARY_OPERATOR(op, A, B)                                     \
  template <class Native, int K>                                               \
  inline auto operator op(const A& a, const B& b) {                            \
    Lanes<decltype(partOf(a, 0) op partOf(b, 0)), K> out;                      \
    for (int k = 0; k < K; ++k) out.part[k] = partOf(a, k) op partOf(b, k);    \
    return out;                                                                \
  }
#define UAM_LANES_OPERATOR(op)                                                 \
  UAM_LANES_BINARY_OPERATOR(op, Lanes<Native UAM_COMMA K>, Lanes<Native UAM_COMMA K>) \
  UAM_LANES_BINARY_OPERATOR(op, Lanes<Native UAM_COMMA K>, double)             \
  UAM_LANES_BINARY_OPERATOR(op, double, Lanes<Native UAM_COMMA K>)
#define UAM_COMMA ,
UAM_LANES_OPERATOR(+)
UAM_LANES_OPERATOR(-)
UAM_LANES_OPERATOR(*)
UAM_LANES_OPERATOR(/)
UAM_LANES_OPERATOR(<)
UAM_LANES_OPERATOR(>=)
#undef UAM_COMMA
#undef UAM_LANES_OPERATOR
#undef UAM_LANES_BINARY_OPERATOR

template <class Native, int K>
inline Lanes<Native, K> operator-(const Lanes<Native, K>& a) {
  Lanes<Native, K> out;
  for (int k = 0; k < K; ++k) out.part[k] = -a.part[k];
  return out;
}

/// Per lane: @p if_true where @p mask is set, else @p if_false.
template <class Mask, class Native, int K>
inline Lanes<Native, K> select(const Lanes<Mask, K>& mask, const Lanes<Native, K>& if_true,
                               const Lanes<Native, K>& if_false) {
  Lanes<Native, K> out;
  for (int k = 0; k < K; ++k) out.part[k] = mask.part[k] ? if_true.part[k] : if_false.part[k];
  return out;
}

/// x^exponent per lane of a GCC vector (no pow instruction).
template <class V>
inline V powPerLane(V x, double exponent) {
  V out = x;
  for (int k = 0; k < static_cast<int>(sizeof(V) / sizeof(double)); ++k) out[k] = std::pow(x[k], exponent);
  return out;
}

/// Natural logarithm of each lane (Cephes log: x = m 2^e with m in [sqrt(1/2), sqrt(2)),
/// ln(1 + f) = f - f^2 / 2 + f^3 P(f) / Q(f), f = m - 1; e ln 2 added in two parts). U: unsigned 64-bit
/// lanes of V's width. With kAnyInput: zero gives -inf, +inf gives +inf, negative and NaN give NaN,
/// subnormals are scaled first; without, every lane must hold a positive, normal, finite number.
template <class V, class U, bool kAnyInput>
inline V logLanes(V x) {
  const V min_normal = (V{} + 0x1p-1022);
  const auto subnormal = x < min_normal;
  const V scaled = kAnyInput ? (subnormal ? x * 0x1p54 : x) : x;
  const U bits = (U)scaled;
  V e = (V)((bits >> 52) | 0x4330000000000000ULL) - 0x1p52 - 1022.0;  // exponent of m in [0.5, 1)
  if (kAnyInput) e = subnormal ? e - 54.0 : e;
  const V m = (V)((bits & 0x000fffffffffffffULL) | 0x3fe0000000000000ULL);
  const auto low = m < (V{} + 0.70710678118654752440);
  e = low ? e - 1.0 : e;
  const V f = low ? (m + m) - 1.0 : m - 1.0;
  const V p = ((((1.01875663804580931796e-4 * f + 4.97494994976747001425e-1) * f + 4.70579119878881725854e0) * f +
                1.44989225341610930846e1) * f + 1.79368678507819816313e1) * f + 7.70838733755885391666e0;
  const V q = ((((f + 1.12873587189167450590e1) * f + 4.52279145837532221105e1) * f + 8.29875266912776603211e1) * f +
               7.11544750618563894466e1) * f + 2.31251620126765340583e1;
  const V z = f * f;
  V y = f * z * p / q;
  y = y + e * -2.121944400546905827679e-4;
  y = y - 0.5 * z;
  V r = f + y;
  r = r + e * 0.693359375;
  if (!kAnyInput) return r;
  const V inf = (V{} + __builtin_inf());
  r = x > (V{} + 0.0) ? r : (x == (V{} + 0.0) ? -inf : (V{} + __builtin_nan("")));
  return x == inf ? inf : r;
}

typedef Lanes<Native, kInterleaved> V;

inline V sqrtOf(V x) { return eachPart<kInterleaved>(sqrtPart, x); }
/// ln per lane; the branch without the special cases when every lane is positive, normal and finite (the
/// same numbers: those cases only select other lanes).
inline V logOf(V x) {
  const Native min_normal = Native{} + 0x1p-1022, inf = Native{} + __builtin_inf();
  bool ordinary = true;
  for (const Native& part : x.part) ordinary = ordinary && allLanesSet((part >= min_normal) & (part < inf));
  if (ordinary) return eachPart<kInterleaved>(logLanes<Native, U, false>, x);
  return eachPart<kInterleaved>(logLanes<Native, U, true>, x);
}

/// max(x, 0) per lane by the max instruction: max(0, x) gives x for a NaN x, as std::max(x, 0.0) does.
inline V nonNegative(V x) {
  for (Native& part : x.part) part = maxPart(Native{}, part);
  return x;
}
inline V powOf(V x, double exponent) {
  if (exponent == 0.5) return sqrtOf(x);
  for (Native& part : x.part) part = powPerLane(part, exponent);
  return x;
}
inline V loadOf(const double* p) {
  constexpr int kPartLanes = sizeof(Native) / sizeof(double);
  V out;
  for (int k = 0; k < kInterleaved; ++k) __builtin_memcpy(&out.part[k], p + k * kPartLanes, sizeof(Native));
  return out;
}
inline void storeOf(double* p, V x) {
  constexpr int kPartLanes = sizeof(Native) / sizeof(double);
  for (int k = 0; k < kInterleaved; ++k) __builtin_memcpy(p + k * kPartLanes, &x.part[k], sizeof(Native));
}
