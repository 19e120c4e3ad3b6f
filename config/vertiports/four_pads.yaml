# Early expanded operations (docs/scheduling.md, dissertation 5.2.2): four pads on a square around the
# centroid under MF1 (first pad north, counter-clockwise).
name: four_pads
layout: polygon
num_pads: 4
pad_radius_m: 45.0         # a square of side 63.6 m: the 61 m (200 ft) minimum pad spacing
min_pad_spacing_m: 61.0    # smallest centre-to-centre pad distance allowed [m]
metering_gate_radius_m: 400.0
transition_time_s: 30.0
meter_fix_altitude_m: 5.0
pad_zone_radius_m: 75.0    # "over the pads": inside this radius around the centroid [m]
map_x_m: 0.0
map_y_m: 0.0
map_z_m: 0.0
