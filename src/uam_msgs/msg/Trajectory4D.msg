# Energy-optimal 4D trajectory of one aircraft from its start state to the meter fix.
# The 2D (along-track, altitude) profile is placed on the lateral route: the planned route polyline when the
# request has one (OptimizeTrajectory route_planner), else the straight line along approach_bearing. Each point's
# along_track is the arc length flown along that route; velocity is ground_speed along the route's direction there.

std_msgs/Header header          # stamp: start time t0 of the trajectory (ROS time); frame_id: "vertiport"
string aircraft_id
string vehicle_type
uint8 conop                     # delay-absorption concept (see OptimizeTrajectory.srv CONOP_*)
time rta                        # required time of arrival at the meter fix (ROS time)
float64 approach_bearing        # direction from the vertiport to the start point [rad], ENU (0 = east, CCW)
float64 energy                  # total energy [J]
float64 tod_along_track         # top of descent, along-track from the start [m]
duration tod_time               # top of descent, time from the start [s]
uint32 rta_revision             # RtaAssignment.revision this trajectory was planned for (0 = a service call)
uint64 scheduler_epoch          # RtaAssignment.scheduler_epoch it was planned for (0 = a service call)
string planner                  # the trajectory worker that planned it (node name)
Trajectory4DPoint[] points      # samples at a fixed step plus the collocation points, increasing time
