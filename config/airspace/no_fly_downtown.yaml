# No-fly zones near the vertiport (docs/lateral_route.md), ENU metres in the vertiport frame (x east, y north).
# Read by uam_route --no-fly and uam_trajopt::loadNoFlyZones. Each zone: a name and either
#   circle: {center_m: [x, y], radius_m: r}
# or
#   polygon_m: [[x, y], ...]   (convex; vertices in order, either orientation)
description: "example: a stadium and a hospital under the eastern approach"
no_fly:
  - name: stadium
    circle: {center_m: [10000.0, 300.0], radius_m: 1500.0}
  - name: hospital
    polygon_m: [[4000.0, -1500.0], [6000.0, -1500.0], [6000.0, 800.0], [4000.0, 800.0]]
