# Published on /uam/trajopt_workers by every trajectory-optimizer worker at a fixed wall-clock period.
# Workers that heard each other within worker_timeout_s share the aircraft among themselves by
# rendezvous hashing of the aircraft id (docs/reliability.md); a silent worker's aircraft move.

std_msgs/Header header      # stamp: ROS time of publication
string worker_id            # node name of the worker (the hashing key)
float64 period_s            # heartbeat period [s, wall clock]
uint32 queued               # aircraft waiting for a solve in this worker
uint32 in_progress          # solves running now
uint32 owned                # aircraft this worker currently owns
uint64 planned              # trajectories published since start
