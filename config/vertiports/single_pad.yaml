# Emergent operations (docs/scheduling.md, dissertation 5.2.1): one pad under MF1.
name: single_pad
layout: point              # point | line | polygon | explicit (then pad_positions: [[x, y], ...] in m)
num_pads: 1
pad_radius_m: 0.0          # pads' distance from the centroid [m]
metering_gate_radius_m: 400.0   # metering gates (expanded ops) [m]
transition_time_s: 30.0    # ETA(MF1) = ETA(MG) + transition (expanded ops) [s]
meter_fix_altitude_m: 5.0  # end of the descent above the pad (= landing) [m]
pad_zone_radius_m: 60.0    # "over the pads": an aircraft inside this radius occupies its pad [m]
min_pad_spacing_m: 61.0    # smallest centre-to-centre distance of two pads [m] (200 ft)
map_x_m: 0.0               # vertiport origin in the map frame [m]
map_y_m: 0.0
map_z_m: 0.0
