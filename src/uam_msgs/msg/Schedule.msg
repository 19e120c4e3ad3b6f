# The whole current arrival schedule (published latched on /uam/schedule).

std_msgs/Header header      # stamp: time the schedule was computed (ROS time); frame_id: "vertiport"
string method               # fcfs, ils-ta, ils-milp, exact
string objective            # makespan, total-delay, weighted-deviation
string operations           # emergent, expanded
uint32 num_pads             # number of landing pads
time makespan               # RTA of the last arrival (ROS time)
float64 cost                # objective value (makespan objective: seconds after header.stamp) [s or weighted s]
float64 solve_time          # wall-clock time of the scheduling run [s]
uint32 num_late             # number of LATE assignments
uint64 scheduler_epoch      # scheduler instance (its start, wall-clock ns since 1970): changes on a restart
uint32 sequence             # increments with every schedule this scheduler instance publishes
RtaAssignment[] assignments # in landing order (the current assignment of every tracked aircraft)
