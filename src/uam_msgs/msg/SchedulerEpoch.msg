# Published latched on /uam/scheduler_epoch by the scheduler when it starts. A new epoch means the
# scheduler (re)started with no memory of earlier requests: every aircraft re-announces itself, the
# ones holding a frozen or committed slot with EtaRequest.ACTION_COMMIT (docs/reliability.md).

std_msgs/Header header      # stamp: ROS time of the start; frame_id: "vertiport"
uint64 epoch                # wall-clock start time [ns since 1970], unique per scheduler instance
string node                 # node name of the scheduler
