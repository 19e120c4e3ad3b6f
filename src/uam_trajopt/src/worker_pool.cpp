// WorkerPool: heartbeat membership, rendezvous ownership, assignment / trajectory bookkeeping.
#include <uam_trajopt/worker_pool.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace uam_trajopt
{
void WorkerPoolParams::validate() const
{
  if (!std::isfinite(heartbeat_period_s) || heartbeat_period_s <= 0.0)
    throw std::invalid_argument("heartbeat_period_s must be positive and finite, got " +
                                std::to_string(heartbeat_period_s));
  if (!std::isfinite(worker_timeout_s) || worker_timeout_s <= heartbeat_period_s)
    throw std::invalid_argument("worker_timeout_s must be finite and above heartbeat_period_s, got " +
                                std::to_string(worker_timeout_s));
}

std::uint64_t fnv1a64(const std::string& bytes)
{
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : bytes)
  {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::uint64_t rendezvousWeight(const std::string& worker_id, const std::string& aircraft_id)
{
  std::string key = worker_id;
  key.push_back('\0');
  key += aircraft_id;
  std::uint64_t z = fnv1a64(key) + 0x9E3779B97F4A7C15ULL;  // splitmix64 finalizer
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::string rendezvousOwner(const std::vector<std::string>& workers, const std::string& aircraft_id)
{
  std::string best;
  std::uint64_t best_weight = 0;
  for (const std::string& w : workers)
  {
    const std::uint64_t weight = rendezvousWeight(w, aircraft_id);
    if (best.empty() || weight > best_weight || (weight == best_weight && w < best))
    {
      best = w;
      best_weight = weight;
    }
  }
  return best;
}

WorkerPool::WorkerPool(std::string self_id, WorkerPoolParams params) : self_(std::move(self_id)), params_(params)
{
  if (self_.empty())
    throw std::invalid_argument("worker id is empty");
  params_.validate();
  last_live_ = {self_};
}

void WorkerPool::heard(const std::string& worker_id, double now_s)
{
  if (worker_id.empty() || worker_id == self_ || !std::isfinite(now_s))
    return;
  double& t = last_heard_s_[worker_id];
  t = std::max(t, now_s);
}

std::vector<std::string> WorkerPool::liveWorkers(double now_s) const
{
  std::vector<std::string> live{self_};
  for (const auto& w : last_heard_s_)
    if (now_s - w.second <= params_.worker_timeout_s)
      live.push_back(w.first);
  std::sort(live.begin(), live.end());
  return live;
}

bool WorkerPool::membershipChanged(double now_s)
{
  for (auto it = last_heard_s_.begin(); it != last_heard_s_.end();)
    it = now_s - it->second > 10.0 * params_.worker_timeout_s ? last_heard_s_.erase(it) : std::next(it);
  std::vector<std::string> live = liveWorkers(now_s);
  if (live == last_live_)
    return false;
  last_live_ = std::move(live);
  return true;
}

std::string WorkerPool::owner(const std::string& aircraft_id, double now_s) const
{
  return rendezvousOwner(liveWorkers(now_s), aircraft_id);
}

bool WorkerPool::assignment(const std::string& aircraft_id, AssignmentKey key, bool withdrawn)
{
  auto it = assignments_.find(aircraft_id);
  if (it != assignments_.end() && key < it->second.key)
    return false;
  assignments_[aircraft_id] = Assignment{key, withdrawn};
  return true;
}

bool WorkerPool::latestAssignment(const std::string& aircraft_id, AssignmentKey& key) const
{
  auto it = assignments_.find(aircraft_id);
  if (it == assignments_.end())
    return false;
  key = it->second.key;
  return true;
}

void WorkerPool::planned(const std::string& aircraft_id, AssignmentKey key)
{
  auto it = planned_.find(aircraft_id);
  if (it == planned_.end() || it->second < key)
    planned_[aircraft_id] = key;
}

void WorkerPool::attempted(const std::string& aircraft_id, AssignmentKey key)
{
  attempted_[aircraft_id] = key;
}

void WorkerPool::forgetAttempt(const std::string& aircraft_id)
{
  attempted_.erase(aircraft_id);
}

std::vector<std::string> WorkerPool::toPlan(double now_s) const
{
  const std::vector<std::string> live = liveWorkers(now_s);
  std::vector<std::string> ids;
  for (const auto& a : assignments_)
  {
    if (a.second.withdrawn || rendezvousOwner(live, a.first) != self_)
      continue;
    auto p = planned_.find(a.first);
    if (p != planned_.end() && !(p->second < a.second.key))
      continue;  // a trajectory for this assignment (or a newer one) exists
    auto t = attempted_.find(a.first);
    if (t != attempted_.end() && t->second == a.second.key)
      continue;
    ids.push_back(a.first);
  }
  return ids;  // std::map iteration: sorted
}

std::size_t WorkerPool::ownedCount(double now_s) const
{
  const std::vector<std::string> live = liveWorkers(now_s);
  std::size_t n = 0;
  for (const auto& a : assignments_)
    if (!a.second.withdrawn && rendezvousOwner(live, a.first) == self_)
      ++n;
  return n;
}

}  // namespace uam_trajopt
