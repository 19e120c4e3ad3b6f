#include "uam_scheduler/battery_policy.h"

#include "detail.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "uam_scheduler/arrival_manager.h"

namespace uam_scheduler
{
namespace
{
using detail::requireFiniteNonNegative;
std::string number(double v) { return detail::formatNumber(v); }
}  // namespace

std::string toString(LatestSource source)
{
  switch (source)
  {
    case LatestSource::Given:
      return "given";
    case LatestSource::Nominal:
      return "nominal";
    case LatestSource::Battery:
      return "battery";
  }
  return "unknown";
}

void BatteryPolicy::validate() const { requireFiniteNonNegative(priority_margin_s, "priority_margin_s"); }

void AssessmentCacheRule::validate() const
{
  requireFiniteNonNegative(soc_tolerance, "assess_cache_soc_tolerance");
  requireFiniteNonNegative(distance_tolerance_m, "assess_cache_distance_m");
}

bool hasKnownStateOfCharge(double state_of_charge) { return state_of_charge > 0.0 && state_of_charge <= 1.0; }

bool needsBatteryAssessment(const ArrivalRequest& request, const BatteryPolicy& policy)
{
  return policy.battery_aware && request.boundary_error.empty() &&
         (request.action == RequestAction::Update || request.action == RequestAction::Commit) &&
         hasKnownStateOfCharge(request.state_of_charge);
}

bool attachBatteryAssessment(ArrivalRequest& request, const BatteryPolicy& policy,
                             const BatteryLatestProvider& provider)
{
  request.battery.reset();
  if (!needsBatteryAssessment(request, policy) || !provider)
    return false;
  request.battery = provider(request);
  return request.battery.has_value();
}

LatestDecision decideLatest(const BatteryPolicy& policy, double given_latest_s, double nominal_latest_s,
                            const std::optional<BatteryAssessment>& assessment)
{
  LatestDecision d;
  const bool given = !std::isnan(given_latest_s);
  d.latest_s = given ? given_latest_s : nominal_latest_s;
  d.source = given ? LatestSource::Given : LatestSource::Nominal;
  if (!policy.battery_aware || !assessment)
    return d;
  const BatteryAssessment& a = *assessment;
  if (!std::isfinite(a.latest_arrival_s) || !insideRosTimeRange(a.latest_arrival_s))
  {
    d.note = "battery assessment unusable (latest arrival " + number(a.latest_arrival_s) + " s): latest " +
             toString(d.source);
    return d;
  }
  const double margin_s = std::isfinite(a.margin_s) && a.margin_s > 0.0 ? a.margin_s : 0.0;
  d.priority = margin_s < policy.priority_margin_s;
  d.battery_feasible = a.feasible;
  std::string note;
  if (given && given_latest_s < a.latest_arrival_s)
    note = "latest: the given " + number(given_latest_s) + " s, earlier than the battery's " +
           number(a.latest_arrival_s) + " s";
  else
  {
    d.latest_s = a.latest_arrival_s;
    d.source = LatestSource::Battery;
    d.battery_margin_s = margin_s;
    if (given && a.latest_arrival_s < given_latest_s)
      note = "latest: the battery's " + number(a.latest_arrival_s) + " s, earlier than the given " +
             number(given_latest_s) + " s";
  }
  if (d.priority)
    note += std::string(note.empty() ? "" : "; ") + "priority: battery margin " + number(margin_s) +
            " s < priority_margin_s " + number(policy.priority_margin_s) + " s";
  d.note = note;
  return d;
}

BatteryAssessmentCache::BatteryAssessmentCache(const AssessmentCacheRule& rule) : rule_(rule) { rule_.validate(); }

std::optional<BatteryAssessment> BatteryAssessmentCache::find(const std::string& aircraft_id,
                                                              const AssessedState& state) const
{
  const auto it = entries_.find(aircraft_id);
  if (it == entries_.end())
    return std::nullopt;
  const AssessedState& cached = it->second.first;
  if (cached.vehicle_type != state.vehicle_type ||
      !(std::fabs(cached.state_of_charge - state.state_of_charge) <= rule_.soc_tolerance) ||
      !(std::fabs(cached.state_of_charge_std - state.state_of_charge_std) <= rule_.soc_tolerance) ||
      !(std::fabs(cached.distance_to_go_m - state.distance_to_go_m) <= rule_.distance_tolerance_m))
    return std::nullopt;
  return it->second.second;
}

std::optional<BatteryAssessment> BatteryAssessmentCache::newest(const std::string& aircraft_id) const
{
  const auto it = entries_.find(aircraft_id);
  if (it == entries_.end())
    return std::nullopt;
  return it->second.second;
}

void BatteryAssessmentCache::store(const std::string& aircraft_id, const AssessedState& state,
                                   const BatteryAssessment& assessment)
{
  entries_[aircraft_id] = { state, assessment };
}

void BatteryAssessmentCache::erase(const std::string& aircraft_id) { entries_.erase(aircraft_id); }

void BatteryAssessmentCache::retain(const std::function<bool(const std::string&)>& keep)
{
  for (auto it = entries_.begin(); it != entries_.end();)
    it = keep(it->first) ? std::next(it) : entries_.erase(it);
}

}  // namespace uam_scheduler
