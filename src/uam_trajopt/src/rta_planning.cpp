#include <uam_trajopt/rta_planning.h>

#include <cmath>

namespace uam_trajopt
{
bool RtaPlanningMemory::claim(const std::string& id, double arrival_s)
{
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = planned_arrival_s_.find(id);
  if (it != planned_arrival_s_.end() && std::fabs(it->second - arrival_s) < kSameArrival_s)
    return false;
  planned_arrival_s_[id] = arrival_s;
  return true;
}

void RtaPlanningMemory::release(const std::string& id, double arrival_s)
{
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = planned_arrival_s_.find(id);
  if (it != planned_arrival_s_.end() && it->second == arrival_s)
    planned_arrival_s_.erase(it);
}

std::shared_ptr<const TrajectoryResult> RtaPlanningMemory::warmStart(const std::string& id) const
{
  if (id.empty())
    return nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = last_.find(id);
  return it == last_.end() ? nullptr : it->second;
}

void RtaPlanningMemory::remember(const std::string& id, const TrajectoryResult& result)
{
  if (id.empty())
    return;
  auto keep = std::make_shared<TrajectoryResult>(result);
  keep->profile.clear();
  std::lock_guard<std::mutex> lock(mutex_);
  last_[id] = keep;
}

}  // namespace uam_trajopt
