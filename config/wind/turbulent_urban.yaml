# The urban grid plus the turbulence the simulator flies: a forecast bias and a Gauss-Markov gust per
# component (east, north, up). The planner sees the grid alone; the simulated aircraft the grid + bias +
# gust. tau = L / V with the low-altitude scale lengths of MIL-HDBK-1797 at 300 m (L_u = L_v ~ 305 m,
# L_w = h = 300 m) at 30 m/s.
description: urban grid with turbulence
type: gridded
file: urban_grid.csv
outside: clamp
turbulence:
  seed: 7
  bias_mps: [0.5, -0.3, 0.0]
  sigma_mps: [1.5, 1.5, 0.8]
  tau_s: [10.0, 10.0, 10.0]
