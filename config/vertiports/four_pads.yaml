# Early expanded operations (docs/scheduling.md, dissertation 5.2.2): four pads on a square around the
# centroid under MF1 (first pad north, counter-clockwise).
name: four_pads
layout: polygon
num_pads: 4
pad_radius_m: 30.0
metering_gate_radius_m: 400.0
transition_time_s: 30.0
meter_fix_altitude_m: 5.0
pad_zone_radius_m: 60.0
map_x_m: 0.0
map_y_m: 0.0
map_z_m: 0.0
