/// @file worker_pool.h
/// @brief Membership and aircraft ownership of the trajectory-optimizer workers (docs/reliability.md,
/// guarantee 5). ROS-free: the node feeds it heartbeats, assignments and planned trajectories.
///
/// Workers that heard each other within worker_timeout_s share the aircraft by rendezvous
/// (highest-random-weight) hashing: the owner of an aircraft is the live worker with the largest
/// FNV-1a 64 hash of (worker id, aircraft id). Removing a worker moves only its own aircraft, each to
/// the live worker with the next-largest weight; no other aircraft moves (Thaler and Ravishankar,
/// "Using name-based mappings to increase hit rates", IEEE/ACM Trans. Networking 6(1), 1998).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace uam_trajopt
{
/// Worker-pool parameters (rosparam of the node, config/solver/trajopt.yaml).
struct WorkerPoolParams
{
  double heartbeat_period_s = 0.5;  ///< heartbeat publication period [s, wall clock]
  double worker_timeout_s = 2.0;    ///< a worker silent this long is dead [s, wall clock]
  /// Throws std::invalid_argument naming the parameter: both positive and finite, and
  /// worker_timeout_s > heartbeat_period_s.
  void validate() const;
};

/// Scheduler assignment key: (scheduler_epoch, revision), ordered lexicographically.
struct AssignmentKey
{
  std::uint64_t epoch = 0;
  std::uint32_t revision = 0;
  bool operator==(const AssignmentKey& o) const { return epoch == o.epoch && revision == o.revision; }
  bool operator!=(const AssignmentKey& o) const { return !(*this == o); }
  bool operator<(const AssignmentKey& o) const
  {
    return epoch < o.epoch || (epoch == o.epoch && revision < o.revision);
  }
};

/// FNV-1a 64-bit hash of a byte string (stable across processes, hosts and compilers).
std::uint64_t fnv1a64(const std::string& bytes);

/// Rendezvous weight of (worker, aircraft): FNV-1a 64 of worker id, a 0 separator and aircraft id,
/// passed through a 64-bit finalizer (splitmix64) so that ids sharing a prefix still spread.
std::uint64_t rendezvousWeight(const std::string& worker_id, const std::string& aircraft_id);

/// The worker of `workers` with the largest rendezvous weight for `aircraft_id` (ties: smaller id);
/// empty if `workers` is empty.
std::string rendezvousOwner(const std::vector<std::string>& workers, const std::string& aircraft_id);

/// Membership, ownership and planning bookkeeping of one worker. Not thread-safe (the node locks).
/// Times are wall-clock seconds on any monotonic clock the caller uses consistently.
class WorkerPool
{
public:
  /// self_id: this worker's id (its node name); params are validated (throws std::invalid_argument).
  WorkerPool(std::string self_id, WorkerPoolParams params = WorkerPoolParams());

  const std::string& self() const { return self_; }
  const WorkerPoolParams& params() const { return params_; }

  /// Records a heartbeat of `worker_id` at `now_s` (this worker's own heartbeats are ignored).
  void heard(const std::string& worker_id, double now_s);

  /// Workers heard within worker_timeout_s before now_s, plus this worker; sorted.
  std::vector<std::string> liveWorkers(double now_s) const;

  /// True if the live set at now_s differs from the one at the previous call (first call: true if
  /// another worker is live). Forgets workers silent for 10 timeouts.
  bool membershipChanged(double now_s);

  /// Owner of `aircraft_id` among the live workers at now_s.
  std::string owner(const std::string& aircraft_id, double now_s) const;
  bool owns(const std::string& aircraft_id, double now_s) const { return owner(aircraft_id, now_s) == self_; }

  /// Records the latest assignment of an aircraft; an older key than the one held is ignored.
  /// Returns true if it was recorded.
  bool assignment(const std::string& aircraft_id, AssignmentKey key, bool withdrawn);

  /// Latest recorded assignment key of `aircraft_id` (false if none).
  bool latestAssignment(const std::string& aircraft_id, AssignmentKey& key) const;

  /// Records that some worker published a trajectory for `aircraft_id` planned for `key`.
  void planned(const std::string& aircraft_id, AssignmentKey key);

  /// Records that this worker took `aircraft_id`'s assignment `key` into its queue (or solved it
  /// without success): toPlan no longer lists it for that key; forgetAttempt() undoes it.
  void attempted(const std::string& aircraft_id, AssignmentKey key);
  void forgetAttempt(const std::string& aircraft_id);

  /// Aircraft this worker owns at now_s whose latest assignment is not withdrawn, has no
  /// trajectory yet and was not attempted by this worker; sorted by id.
  std::vector<std::string> toPlan(double now_s) const;

  /// Number of aircraft with a live (not withdrawn) assignment that this worker owns at now_s.
  std::size_t ownedCount(double now_s) const;

private:
  struct Assignment
  {
    AssignmentKey key;
    bool withdrawn = false;
  };
  std::string self_;
  WorkerPoolParams params_;
  std::map<std::string, double> last_heard_s_;        ///< other workers -> last heartbeat [s]
  std::vector<std::string> last_live_;                ///< live set at the last membershipChanged()
  std::map<std::string, Assignment> assignments_;     ///< aircraft -> latest assignment
  std::map<std::string, AssignmentKey> planned_;      ///< aircraft -> key of the newest trajectory
  std::map<std::string, AssignmentKey> attempted_;    ///< aircraft -> key this worker queued
};

}  // namespace uam_trajopt
