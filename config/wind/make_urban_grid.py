#!/usr/bin/env python3
"""Writes urban_grid.csv: an urban-like gridded wind over the 20 km approach (docs/wind.md "Examples").

Grid: x, y in [-26, 26] km every 2 km, h in [0, 1000] m every 250 m (27 x 27 x 5 nodes), ENU metres
in the vertiport frame. Air velocity (east, north, up) in m/s:
  background  a westerly (air moving east) of 4 m/s at the ground rising linearly to 6 m/s at 1000 m;
  channel     a street-canyon-like band 20 degrees north of east through (0, -4 km): inside it the air
              moves along the band at 14 m/s; the blend weight is exp(-d^2 / (2 s^2)) with d the distance
              across the band and s = 2.5 km, times 1 up to 500 m falling linearly to 0.5 at 1000 m;
  vertical    no vertical wind (the w_up_mps column is written as 0).
Run: python3 make_urban_grid.py  (standard library only; rewrites urban_grid.csv next to this script).
"""
import math
import os

X_NODES_M = [-26000.0 + 2000.0 * i for i in range(27)]
Y_NODES_M = X_NODES_M
H_NODES_M = [250.0 * k for k in range(5)]
BAND_ANGLE_RAD = math.radians(20.0)     # ENU, counter-clockwise from east
BAND_ORIGIN_M = (0.0, -4000.0)
BAND_SIGMA_M = 2500.0
BAND_SPEED_MPS = 14.0


def background(h_m):
    return (4.0 + 2.0 * h_m / 1000.0, 0.0)


def band_weight(x_m, y_m, h_m):
    across_m = (-(x_m - BAND_ORIGIN_M[0]) * math.sin(BAND_ANGLE_RAD)
                + (y_m - BAND_ORIGIN_M[1]) * math.cos(BAND_ANGLE_RAD))
    height_factor = 1.0 if h_m <= 500.0 else 1.0 - 0.5 * (h_m - 500.0) / 500.0
    return math.exp(-0.5 * (across_m / BAND_SIGMA_M) ** 2) * height_factor


def wind(x_m, y_m, h_m):
    east, north = background(h_m)
    g = band_weight(x_m, y_m, h_m)
    east = (1.0 - g) * east + g * BAND_SPEED_MPS * math.cos(BAND_ANGLE_RAD)
    north = (1.0 - g) * north + g * BAND_SPEED_MPS * math.sin(BAND_ANGLE_RAD)
    return east, north, 0.0


def main():
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "urban_grid.csv")
    with open(path, "w") as out:
        out.write("# urban_grid.csv: written by make_urban_grid.py (see its docstring)\n")
        out.write("x_m,y_m,h_m,w_east_mps,w_north_mps,w_up_mps\n")
        for h in H_NODES_M:
            for y in Y_NODES_M:
                for x in X_NODES_M:
                    e, n, u = wind(x, y, h)
                    out.write("%.0f,%.0f,%.0f,%.4f,%.4f,%.4f\n" % (x, y, h, e, n, u))


if __name__ == "__main__":
    main()
