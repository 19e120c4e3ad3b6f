# Kinematic and energy state of one aircraft on its approach to the vertiport.
# Positions are ENU (REP-103: x east, y north, z up) in header.frame_id
# (normally "vertiport", origin at the pad centroid, z = 0 at pad level).

uint8 PHASE_UNKNOWN=0
uint8 PHASE_CRUISE=1        # level cruise toward the vertiport
uint8 PHASE_TRANSITION=2    # tilt-wing conversion / deceleration at constant altitude
uint8 PHASE_HOVER=3         # hover (delay absorption)
uint8 PHASE_DESCENT=4       # descent to the meter fix / pad
uint8 PHASE_LANDED=5        # on the pad
uint8 PHASE_DIVERTED=6      # left the arrival stream (advised to divert)

std_msgs/Header header      # stamp: time of this state (ROS time); frame_id: "vertiport"
string aircraft_id          # unique aircraft / flight identifier
string vehicle_type         # vehicle config name, e.g. ehang184, vahana, phantom4
uint8 phase                 # one of PHASE_*

float64 distance_to_go      # along-track distance left to the vertiport [m]
float64 along_track         # along-track distance flown since the trajectory start [m]
float64 altitude            # altitude above the pad [m]
float64 ground_speed        # horizontal speed along the path [m/s], >= 0
float64 vertical_speed      # climb rate [m/s], positive up
float64 approach_bearing    # direction from the vertiport to the aircraft [rad], ENU (0 = east, CCW positive)
geometry_msgs/Point position      # ENU position in header.frame_id [m]
geometry_msgs/Vector3 velocity    # ENU velocity in header.frame_id [m/s]

float64 power               # electrical power drawn [W]
float64 energy_used         # energy used since the trajectory start [J]
float64 state_of_charge     # battery state of charge [-], 0..1: the pack cell model's end-of-discharge event
                            # state (docs/battery.md); NaN when unknown
float64 state_of_charge_std # standard deviation of state_of_charge [-] (0 or NaN: not given)
float64 battery_voltage     # pack terminal voltage [V] (NaN when unknown)
float64[] battery_cell_state            # onboard estimate of one representative cell's state, in the order q_nB,
                                        # q_nS, q_pB, q_pS [C], V_o, V_sn, V_sp [V], t_b [K] (docs/battery_estimation.md);
                                        # empty when the aircraft runs no filter
float64[] battery_cell_state_covariance # its covariance, 8 x 8 row-major [units of the entries squared]; empty with it
