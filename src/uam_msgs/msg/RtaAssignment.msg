# Required time of arrival (RTA) at MF1 assigned to one aircraft by the scheduler.

uint8 STATUS_SCHEDULED=0    # RTA within [earliest, latest]
uint8 STATUS_LATE=1         # the latest time cannot be met: advisory to hold or divert (lateness says by how much)
uint8 STATUS_WITHDRAWN=2    # the aircraft was withdrawn from the schedule; rta is meaningless
uint8 STATUS_REJECTED=3     # the request was malformed or shed (message says why); rta is meaningless

uint8 ADVISORY_NONE=0             # nothing to do beyond flying the RTA
uint8 ADVISORY_HOLD_OR_DIVERT=1   # LATE: the latest time cannot be met (hold or divert)
uint8 ADVISORY_DISPLACED=2        # the frozen slot this aircraft held went to a committed aircraft: fly the new rta
uint8 ADVISORY_COMMIT_REFUSED=3   # another aircraft committed to this slot first: leave the descent, fly the new rta

uint8 LATEST_GIVEN=0        # latest came with the request
uint8 LATEST_NOMINAL=1      # no state of charge: latest = eta + U[latest_margin_min_s, latest_margin_max_s]
uint8 LATEST_BATTERY=2      # latest = the battery's (AssessArrival.srv latest_arrival less the class's descent time)

std_msgs/Header header      # stamp: time the schedule was computed (ROS time); frame_id: "vertiport"
string aircraft_id
string vehicle_type
uint8 status                # one of STATUS_*
string message              # human-readable reason / detail
uint8 advisory              # one of ADVISORY_* (docs/reliability.md "Committed slots and conflicts")

time eta                    # ETA at MF1 as requested (ROS time)
time earliest               # earliest time used by the scheduler (ROS time)
time latest                 # latest time used by the scheduler (ROS time)
uint8 latest_source         # one of LATEST_*
bool priority               # scheduled as a priority arrival (request priority, or a small battery margin)
float64 battery_margin      # LATEST_BATTERY: the battery's margin at the assessment [s]; NaN otherwise
time rta                    # required time of arrival at MF1 (ROS time)
time landing_time           # expected landing time on the pad = rta + vertical descent time (ROS time)
uint32 sequence_position    # 1-based landing order
uint32 pad                  # 0-based landing pad index
float64 delay               # rta - eta [s]
float64 lateness            # max(0, rta - latest) [s]
bool frozen                 # inside the frozen horizon: will not change any more
uint32 revision             # increments each time this aircraft's assignment changes
uint64 scheduler_epoch      # scheduler instance (its start, wall-clock ns since 1970): changes on a restart
time request_stamp          # header.stamp of the newest request this message answers (zero: unsolicited change)
uint32 requests_answered    # requests of this aircraft this message answers (several within one batch); 0 = none

VehicleState state          # start state copied from the request (for the trajectory optimizer)
