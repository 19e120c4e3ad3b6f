# Gridded urban-like wind (urban_grid.csv, written by make_urban_grid.py): a 4-6 m/s westerly with a
# 14 m/s street-canyon-like channel 20 deg north of east through (0, -4 km). Outside the grid box
# (x, y beyond +-26 km, h above 1000 m) the nearest boundary value holds.
description: urban grid, westerly background with a 14 m/s channel
type: gridded
file: urban_grid.csv
outside: clamp
