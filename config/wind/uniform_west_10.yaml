# A westerly of 10 m/s at every height: the air moves east, w = (+10, 0, 0) m/s.
description: uniform westerly, 10 m/s from 270 deg
type: uniform
speed_mps: 10.0
from_deg: 270.0
