# ETA request of one arriving aircraft: asks the scheduler for a required time of
# arrival (RTA) at the first metering fix MF1 (cruise altitude above the pad).
# Publish again with the same aircraft_id to update it, with ACTION_COMMIT when the aircraft can no
# longer leave the slot it holds, or with ACTION_WITHDRAW to cancel (docs/reliability.md).

uint8 ACTION_UPDATE=0       # new or updated ETA
uint8 ACTION_WITHDRAW=1     # remove this aircraft from the schedule (landed elsewhere, diverted, cancelled)
uint8 ACTION_COMMIT=2       # the aircraft keeps the slot (slot_rta, slot_pad): its descent has begun, or it
                            # re-announces a frozen slot to a restarted scheduler; conflicts: docs/reliability.md

uint8 CLASS_WINGLESS=0      # multirotor (e.g. ehang184, phantom4)
uint8 CLASS_WINGED=1        # tilt-wing / lift+cruise (e.g. vahana)

std_msgs/Header header      # stamp: time the request was issued (ROS time); frame_id: "vertiport"
string aircraft_id          # unique aircraft / flight identifier
string vehicle_type         # vehicle config name (config/vehicles/<vehicle_type>.yaml)
uint8 vehicle_class         # one of CLASS_*
uint8 action                # one of ACTION_*
uint8 priority              # 0 = normal; > 0 = priority arrival (low battery, medical): earliest reachable slot

time eta                    # estimated time of arrival at MF1 at nominal cruise speed (ROS time)
time earliest               # earliest possible arrival at MF1 (ROS time); zero = let the scheduler compute it
time latest                 # latest acceptable arrival at MF1 (ROS time); zero = let the scheduler compute it

VehicleState state          # aircraft state at header.stamp (start state for the trajectory optimizer)

time slot_rta               # ACTION_COMMIT: the slot's RTA at MF1 (ROS time); zero otherwise
uint32 slot_pad             # ACTION_COMMIT: the slot's 0-based pad
uint32 last_revision        # revision of the last RtaAssignment this aircraft received (0 = none); a
                            # restarted scheduler continues counting from it
