# Power-law shear w(h) = w_ref (max(h, floor) / h_ref)^alpha with alpha = 1/7 (neutral boundary layer):
# 8 m/s at 100 m from the south-west (the air moves north-east); zero at the ground.
description: power-law shear, 8 m/s at 100 m from 225 deg, alpha 1/7
type: uniform
speed_mps: 8.0
from_deg: 225.0
reference_height_m: 100.0
shear_exponent: 0.142857142857
