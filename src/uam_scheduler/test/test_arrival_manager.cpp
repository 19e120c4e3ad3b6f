// ArrivalManager (arrival_manager.h): validation at the boundary, commits and conflicts
// (docs/reliability.md "Committed slots and conflicts"), batching, capacity, restarts, and seeded
// property tests of the schedule invariants after every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "uam_scheduler/arrival_manager.h"

using namespace uam_scheduler;

namespace
{
constexpr double kNow_s = 1.7e9;     // a ROS time in 2023 [s]
constexpr double kSepTol_s = 1e-6;   // separation tolerance (makeSchedule's)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ArrivalManagerParams emergent()
{
  ArrivalManagerParams p;
  p.freeze_horizon_s = 120.0;
  p.hysteresis.threshold_s = 60.0;
  return p;
}

ArrivalManagerParams expanded()
{
  ArrivalManagerParams p = emergent();
  p.rules.mode = OperationsMode::EarlyExpanded;
  p.rules.num_pads = 4;
  return p;
}

ArrivalRequest update(const std::string& id, double eta_s, double stamp_s, const std::string& type = "ehang184")
{
  ArrivalRequest r;
  r.aircraft_id = id;
  r.vehicle_type = type;
  r.vehicle_class = type == "vahana" ? 1 : 0;
  r.action = RequestAction::Update;
  r.stamp_s = stamp_s;
  r.eta_s = eta_s;
  return r;
}

ArrivalRequest commit(const std::string& id, double slot_s, uint32_t pad, double stamp_s,
                      const std::string& type = "ehang184")
{
  ArrivalRequest r = update(id, slot_s, stamp_s, type);
  r.action = RequestAction::Commit;
  r.slot_rta_s = slot_s;
  r.slot_pad = pad;
  return r;
}

const AssignmentOutput* find(const std::vector<AssignmentOutput>& v, const std::string& id)
{
  for (const AssignmentOutput& a : v)
    if (a.aircraft_id == id)
      return &a;
  return nullptr;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// Separation needed between two scheduled aircraft, from the Problem built for them (leader first).
double neededSeparation(const ArrivalManagerParams& p, VehicleClass leader, VehicleClass trailer, bool same_pad)
{
  Arrival a;
  a.id = "l";
  a.vehicle_class = leader;
  a.latest_s = 1.0;
  Arrival b = a;
  b.id = "t";
  b.vehicle_class = trailer;
  const Problem problem = buildProblem({ a, b }, p.rules);
  return same_pad ? std::max(problem.sepAny(0, 1), problem.sepSamePad(0, 1)) : problem.sepAny(0, 1);
}

VehicleClass classOf(const std::string& type) { return type == "vahana" ? VehicleClass::Winged : VehicleClass::Wingless; }

/// Largest separation shortfall over every pair of the schedule [s] (0 = none).
double separationShortfall(const ArrivalManagerParams& p, const std::vector<AssignmentOutput>& schedule)
{
  double worst = 0.0;
  for (size_t i = 0; i < schedule.size(); ++i)
    for (size_t j = 0; j < schedule.size(); ++j)
    {
      if (i == j || schedule[i].rta_s > schedule[j].rta_s || (schedule[i].rta_s == schedule[j].rta_s && i > j))
        continue;
      const double need = neededSeparation(p, classOf(schedule[i].vehicle_type), classOf(schedule[j].vehicle_type),
                                           schedule[i].pad == schedule[j].pad);
      worst = std::max(worst, schedule[i].rta_s + need - schedule[j].rta_s);
    }
  return worst;
}

void expectInsideRosTime(const AssignmentOutput& a)
{
  for (double t : { a.eta_s, a.earliest_s, a.latest_s, a.rta_s, a.landing_time_s, a.request_stamp_s })
    EXPECT_TRUE(insideRosTimeRange(t)) << a.aircraft_id << ": " << t;
}
}  // namespace

// Observed: an ETA at the end of ROS time made latest = eta + margin leave the range and the node exit.
TEST(ArrivalManager, EtaAtEndOfRosTimeIsRejectedNamingTheField)
{
  ArrivalManager m(emergent(), 1);
  auto r = m.submit(update("x", 4294967295.0, kNow_s), kNow_s);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, AnswerStatus::Rejected);
  EXPECT_TRUE(contains(r->message, "eta")) << r->message;
  EXPECT_TRUE(contains(r->message, "max_future_s")) << r->message;
  expectInsideRosTime(*r);

  ArrivalManagerParams unlimited = emergent();
  unlimited.max_future_s = 1e12;  // only the ROS time range check is left
  ArrivalManager m2(unlimited, 1);
  r = m2.submit(update("x", 4294967295.0, kNow_s), kNow_s);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(contains(r->message, "latest")) << r->message;
  EXPECT_TRUE(contains(r->message, "ROS time range")) << r->message;
  const StepResult s = m2.step(kNow_s);
  EXPECT_TRUE(s.outputs.empty());
  EXPECT_EQ(m2.trackedCount(), 0u);
}

TEST(ArrivalManager, EtaIn1970IsRejected)
{
  ArrivalManager m(emergent(), 1);
  const auto r = m.submit(update("old", 1.0, kNow_s), kNow_s);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, AnswerStatus::Rejected);
  EXPECT_TRUE(contains(r->message, "eta")) << r->message;
  EXPECT_TRUE(contains(r->message, "max_past_s")) << r->message;
  EXPECT_EQ(r->requests_answered, 1u);
  EXPECT_DOUBLE_EQ(r->request_stamp_s, kNow_s);
}

TEST(ArrivalManager, UnknownOrEmptyVehicleTypeIsRejected)
{
  ArrivalManager m(emergent(), 1);
  auto r = m.submit(update("u", kNow_s + 600, kNow_s, ""), kNow_s);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(contains(r->message, "empty vehicle_type")) << r->message;
  r = m.submit(update("u", kNow_s + 600, kNow_s, "zeppelin"), kNow_s);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(contains(r->message, "unknown vehicle_type 'zeppelin'")) << r->message;
  EXPECT_FALSE(m.submit(update("u", kNow_s + 600, kNow_s, "phantom4"), kNow_s).has_value());
  EXPECT_EQ(m.counters().requests_rejected, 2u);
}

TEST(ArrivalManager, NonFiniteTimesAreRejected)
{
  ArrivalManager m(emergent(), 1);
  const double inf = std::numeric_limits<double>::infinity();
  auto r = m.submit(update("n", kNaN, kNow_s), kNow_s);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(contains(r->message, "eta is not a finite number")) << r->message;
  r = m.submit(update("n", inf, kNow_s), kNow_s);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(contains(r->message, "eta")) << r->message;
  ArrivalRequest e = update("n", kNow_s + 600, kNow_s);
  e.earliest_s = -inf;
  r = m.submit(e, kNow_s);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(contains(r->message, "earliest")) << r->message;
  ArrivalRequest c = commit("n", kNow_s + 600, 0, kNow_s);
  c.slot_rta_s = kNaN;
  r = m.submit(c, kNow_s);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(contains(r->message, "slot_rta")) << r->message;
  ArrivalRequest b = update("n", kNow_s + 600, kNow_s);
  b.boundary_error = "state.altitude is not a finite number";
  r = m.submit(b, kNow_s);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->message, b.boundary_error);
  EXPECT_EQ(m.queueLength(), 0u);
  for (const AssignmentOutput& out : m.step(kNow_s).outputs)
    expectInsideRosTime(out);
}

// Observed: A held X and was moved; B got X and was frozen; A's commit of X double-booked the pad.
TEST(ArrivalManager, StaleCommitDisplacesFrozenWithoutDoubleBooking)
{
  const ArrivalManagerParams p = emergent();
  ArrivalManager m(p, 1);
  ArrivalRequest a = update("A", kNow_s + 1000, kNow_s);
  a.earliest_s = kNow_s + 1000;
  a.latest_s = kNow_s + 5000;
  m.submit(a, kNow_s);
  const double x = find(m.step(kNow_s).outputs, "A")->rta_s;
  EXPECT_NEAR(x, kNow_s + 1000, 1e-6);
  a.earliest_s = kNow_s + 2000;  // A cannot make X any more
  m.submit(a, kNow_s + 1);
  ArrivalRequest b = update("B", kNow_s + 1000, kNow_s + 1);
  b.earliest_s = kNow_s + 1000;
  b.latest_s = kNow_s + 5000;
  m.submit(b, kNow_s + 1);
  StepResult s = m.step(kNow_s + 1);
  EXPECT_NEAR(find(s.outputs, "B")->rta_s, x, 1e-6);
  s = m.step(kNow_s + 900);  // B within the 120 s frozen horizon
  const AssignmentOutput* frozen_b = find(s.schedule, "B");
  ASSERT_TRUE(frozen_b);
  EXPECT_TRUE(frozen_b->frozen);
  EXPECT_NEAR(frozen_b->rta_s, x, 1e-6);

  m.submit(commit("A", x, 0, kNow_s + 901), kNow_s + 901);
  m.submit(commit("C", x, 0, kNow_s + 901), kNow_s + 901);  // commits later to the same slot
  s = m.step(kNow_s + 901);
  const AssignmentOutput* ra = find(s.outputs, "A");
  const AssignmentOutput* rb = find(s.outputs, "B");
  const AssignmentOutput* rc = find(s.outputs, "C");
  ASSERT_TRUE(ra && rb && rc);
  EXPECT_NEAR(ra->rta_s, x, 1e-6);
  EXPECT_TRUE(ra->frozen);
  EXPECT_TRUE(ra->committed);
  EXPECT_EQ(rb->advisory, Advisory::Displaced);
  EXPECT_TRUE(contains(rb->message, "displaced by committed A")) << rb->message;
  EXPECT_GE(rb->rta_s, x + 173.0 - kSepTol_s);  // emergent: wingless leader 173 s
  EXPECT_EQ(rc->advisory, Advisory::CommitRefused);
  EXPECT_TRUE(contains(rc->message, "commit refused: slot held by committed A")) << rc->message;
  EXPECT_FALSE(rc->committed);
  EXPECT_LE(separationShortfall(p, s.schedule), kSepTol_s);
  EXPECT_EQ(s.schedule.size(), 3u);
}

// Observed: 2000 requests in 0.27 s, 144 answered.
TEST(ArrivalManager, TwoThousandRequestsInOneBatchAreAllAnswered)
{
  const ArrivalManagerParams p = expanded();
  ArrivalManager m(p, 1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> eta(60.0, 7200.0);
  for (int i = 0; i < 2000; ++i)
    EXPECT_FALSE(m.submit(update("f" + std::to_string(i), kNow_s + eta(rng), kNow_s + i * 1e-4,
                                 i % 2 ? "vahana" : "ehang184"),
                          kNow_s + 1)
                     .has_value());
  const StepResult s = m.step(kNow_s + 1);
  ASSERT_EQ(s.outputs.size(), 2000u);
  std::set<std::string> ids;
  for (const AssignmentOutput& out : s.outputs)
  {
    ids.insert(out.aircraft_id);
    EXPECT_EQ(out.requests_answered, 1u);
    EXPECT_TRUE(out.status == AnswerStatus::Scheduled || out.status == AnswerStatus::Late);
    EXPECT_EQ(out.revision, 1u);
  }
  EXPECT_EQ(ids.size(), 2000u);
  EXPECT_EQ(s.schedule.size(), 2000u);
  EXPECT_EQ(m.counters().requests_answered, 2000u);
}

TEST(ArrivalManager, RequestsOfOneAircraftInOneBatchCoalesce)
{
  ArrivalManager m(emergent(), 1);
  m.submit(update("c", kNow_s + 900, kNow_s + 0.1), kNow_s);
  m.submit(update("c", kNow_s + 950, kNow_s + 0.3), kNow_s);
  m.submit(update("c", kNow_s + 920, kNow_s + 0.2), kNow_s);
  const StepResult s = m.step(kNow_s + 1);
  ASSERT_EQ(s.outputs.size(), 1u);
  EXPECT_EQ(s.outputs[0].requests_answered, 3u);
  EXPECT_DOUBLE_EQ(s.outputs[0].request_stamp_s, kNow_s + 0.3);
  EXPECT_DOUBLE_EQ(s.outputs[0].eta_s, kNow_s + 920);  // the last submitted
}

TEST(ArrivalManager, CapacityShedsNewAircraftWithAReason)
{
  ArrivalManagerParams p = emergent();
  p.max_tracked_aircraft = 3;
  ArrivalManager m(p, 1);
  for (int i = 0; i < 5; ++i)
    m.submit(update("s" + std::to_string(i), kNow_s + 600 + 200 * i, kNow_s), kNow_s);
  const StepResult s = m.step(kNow_s);
  ASSERT_EQ(s.outputs.size(), 5u);
  int shed = 0;
  for (const AssignmentOutput& out : s.outputs)
    if (out.status == AnswerStatus::Rejected)
    {
      ++shed;
      EXPECT_TRUE(contains(out.message, "capacity:")) << out.message;
    }
  EXPECT_EQ(shed, 2);
  EXPECT_EQ(m.trackedCount(), 3u);
  EXPECT_EQ(m.counters().requests_shed, 2u);
  // A known aircraft is never shed.
  m.submit(update("s0", kNow_s + 650, kNow_s + 1), kNow_s + 1);
  EXPECT_NE(find(m.step(kNow_s + 1).outputs, "s0")->status, AnswerStatus::Rejected);
}

TEST(ArrivalManager, RestartedManagerKeepsCommittedSlotsAndContinuesRevisions)
{
  ArrivalManager m(emergent(), 2);
  ArrivalRequest r = commit("k", kNow_s + 300, 0, kNow_s);
  r.last_revision = 7;
  m.submit(r, kNow_s);
  m.submit(update("n", kNow_s + 300, kNow_s), kNow_s);  // wants the same time, goes around
  const StepResult s = m.step(kNow_s);
  const AssignmentOutput* k = find(s.outputs, "k");
  ASSERT_TRUE(k);
  EXPECT_EQ(k->revision, 8u);
  EXPECT_EQ(k->scheduler_epoch, 2u);
  EXPECT_TRUE(k->frozen);
  EXPECT_NEAR(k->rta_s, kNow_s + 300, 1e-6);
  EXPECT_GE(find(s.outputs, "n")->rta_s, kNow_s + 300 + 173.0 - kSepTol_s);
}

TEST(ArrivalManager, CommitToMissingPadIsAnUpdate)
{
  ArrivalManager m(emergent(), 1);
  m.submit(commit("p", kNow_s + 500, 3, kNow_s), kNow_s);
  const StepResult s = m.step(kNow_s);
  ASSERT_EQ(s.outputs.size(), 1u);
  EXPECT_EQ(s.outputs[0].pad, 0u);
  EXPECT_FALSE(s.outputs[0].committed);
  EXPECT_TRUE(contains(s.outputs[0].message, "treated as an update")) << s.outputs[0].message;
}

TEST(ArrivalManager, BadParametersThrowNamingTheField)
{
  ArrivalManagerParams p = emergent();
  p.max_past_s = -1.0;
  try
  {
    ArrivalManager m(p, 1);
    FAIL() << "no throw";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_TRUE(contains(e.what(), "max_past_s")) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Property tests: random event sequences, invariants after every step.

class ArrivalManagerProperty : public ::testing::TestWithParam<uint32_t>
{
};

TEST_P(ArrivalManagerProperty, InvariantsHoldAfterEveryStep)
{
  const uint32_t seed = GetParam();
  const ArrivalManagerParams p = seed % 2 ? expanded() : emergent();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto chance = [&](double probability) { return unit(rng) < probability; };
  uint64_t epoch = 100;
  auto manager = std::make_unique<ArrivalManager>(p, epoch);
  double now = kNow_s;
  const int kAircraft = 30, kSteps = 300;

  std::map<std::string, AssignmentOutput> current;        // every live aircraft's current assignment
  std::map<std::string, AssignmentOutput> last_received;  // newest output per aircraft
  std::map<std::string, std::vector<std::pair<double, uint32_t>>> held;  // slots each aircraft held
  uint64_t submitted = 0, answered = 0;
  int restarts = 0, displaced_seen = 0, commits = 0;

  for (int step = 0; step < kSteps; ++step)
  {
    std::set<std::string> committed_now, requested_now, withdrawn_now;
    std::map<std::string, std::vector<std::pair<double, uint32_t>>> committed_slots;
    bool restarted = false;
    const auto send = [&](const ArrivalRequest& r) {
      ++submitted;
      requested_now.insert(r.aircraft_id);
      if (r.action == RequestAction::Commit)
      {
        committed_now.insert(r.aircraft_id);
        committed_slots[r.aircraft_id].emplace_back(r.slot_rta_s, r.slot_pad);
      }
      if (r.action == RequestAction::Withdraw)
        withdrawn_now.insert(r.aircraft_id);
      const auto rejected = manager->submit(r, now);
      if (rejected)
      {
        answered += rejected->requests_answered;
        EXPECT_EQ(rejected->status, AnswerStatus::Rejected);
        expectInsideRosTime(*rejected);
      }
    };
    if (step > 0 && chance(0.02))
    {  // restart: a new manager, re-announced from the last received assignments
      restarted = true;
      ++restarts;
      manager = std::make_unique<ArrivalManager>(p, ++epoch);
      for (const auto& kv : current)
      {
        const AssignmentOutput& a = kv.second;
        ArrivalRequest r = a.frozen ? commit(kv.first, a.rta_s, a.pad, now, a.vehicle_type)
                                    : update(kv.first, a.eta_s, now, a.vehicle_type);
        r.eta_s = a.eta_s;
        r.last_revision = a.revision;
        send(r);
      }
    }
    else
    {
      const int events = std::uniform_int_distribution<int>(0, 4)(rng);
      for (int e = 0; e < events; ++e)
      {
        const std::string id = "a" + std::to_string(std::uniform_int_distribution<int>(0, kAircraft - 1)(rng));
        const std::string type = id.back() % 2 ? "vahana" : "ehang184";
        const auto live = current.find(id);
        const double kind = unit(rng);
        if (live == current.end())
          send(update(id, now + 60.0 + unit(rng) * 1800.0, now, type));
        else if (kind < 0.4)
        {  // ETA update; a frozen aircraft flies its RTA, so its ETA does not pass it
          const AssignmentOutput& a = live->second;
          double eta = now + unit(rng) * 1800.0;
          if (a.frozen)
            eta = a.rta_s - unit(rng) * 60.0;
          send(update(id, eta, now, type));
        }
        else if (kind < 0.65)
        {  // commit of the current slot, as an aircraft sends once descending
          ++commits;
          send(commit(id, live->second.rta_s, live->second.pad, now, type));
        }
        else if (kind < 0.85 && !held[id].empty())
        {  // commit of a stale slot this aircraft held earlier
          ++commits;
          const auto& slot = held[id][std::uniform_int_distribution<size_t>(0, held[id].size() - 1)(rng)];
          send(commit(id, slot.first, slot.second, now, type));
        }
        else
        {
          ArrivalRequest w = update(id, now + 600, now, type);
          w.action = RequestAction::Withdraw;
          send(w);
        }
      }
    }
    const StepResult s = manager->step(now);

    // One output per aircraft, every time in range, answers counted.
    std::set<std::string> output_ids;
    for (const AssignmentOutput& out : s.outputs)
    {
      EXPECT_TRUE(output_ids.insert(out.aircraft_id).second) << "two outputs for " << out.aircraft_id;
      expectInsideRosTime(out);
      answered += out.requests_answered;
      EXPECT_EQ(out.scheduler_epoch, epoch);
    }
    for (const AssignmentOutput& out : s.schedule)
      expectInsideRosTime(out);
    EXPECT_EQ(answered, submitted) << "seed " << seed << " step " << step;

    // Every live aircraft exactly one current assignment; outputs agree with the schedule.
    std::map<std::string, AssignmentOutput> next;
    for (const AssignmentOutput& a : s.schedule)
    {
      EXPECT_TRUE(a.status == AnswerStatus::Scheduled || a.status == AnswerStatus::Late);
      EXPECT_TRUE(next.emplace(a.aircraft_id, a).second) << "two assignments for " << a.aircraft_id;
    }
    for (const AssignmentOutput& out : s.outputs)
    {
      last_received[out.aircraft_id] = out;
      const auto it = next.find(out.aircraft_id);
      if (out.status == AnswerStatus::Scheduled || out.status == AnswerStatus::Late)
      {
        ASSERT_NE(it, next.end()) << out.aircraft_id;
        EXPECT_EQ(it->second.rta_s, out.rta_s);
        EXPECT_EQ(it->second.pad, out.pad);
        EXPECT_EQ(it->second.revision, out.revision);
      }
      else if (out.status == AnswerStatus::Withdrawn)
        EXPECT_EQ(it, next.end()) << out.aircraft_id;
    }
    std::set<std::string> expected_live;
    for (const auto& kv : current)
      expected_live.insert(kv.first);
    for (const std::string& id : s.retired)
      expected_live.erase(id);
    for (const AssignmentOutput& out : s.outputs)
      if (out.status == AnswerStatus::Scheduled || out.status == AnswerStatus::Late)
        expected_live.insert(out.aircraft_id);
      else if (!(out.status == AnswerStatus::Rejected && current.count(out.aircraft_id)))
        expected_live.erase(out.aircraft_id);
    std::set<std::string> live_now;
    for (const auto& kv : next)
      live_now.insert(kv.first);
    EXPECT_EQ(live_now, expected_live) << "seed " << seed << " step " << step;

    // No two assignments closer than the separation.
    EXPECT_LE(separationShortfall(p, s.schedule), kSepTol_s) << "seed " << seed << " step " << step;

    // A frozen assignment moves only when a commit of this step displaced it (or its own commit).
    for (const auto& kv : current)
    {
      const AssignmentOutput& before = kv.second;
      const bool retired = std::find(s.retired.begin(), s.retired.end(), kv.first) != s.retired.end();
      if (!before.frozen || retired)
        continue;  // a retired aircraft that requests again is a new track
      const auto it = next.find(kv.first);
      if (it == next.end())
      {
        EXPECT_TRUE(withdrawn_now.count(kv.first))
            << kv.first << " (frozen) vanished, seed " << seed << " step " << step;
        continue;
      }
      const bool moved = std::fabs(it->second.rta_s - before.rta_s) > 1e-9 || it->second.pad != before.pad;
      if (!moved)
        continue;
      EXPECT_FALSE(restarted) << kv.first << " (frozen) moved by a restart, seed " << seed << " step " << step;
      if (committed_now.count(kv.first))
      {  // its own commit moved it: to a slot it committed to in this step
        const auto& slots = committed_slots[kv.first];
        const AssignmentOutput* out = find(s.outputs, kv.first);
        EXPECT_TRUE(std::any_of(slots.begin(), slots.end(),
                                [&](const std::pair<double, uint32_t>& c) {
                                  return std::fabs(c.first - it->second.rta_s) <= 1e-3 && c.second == it->second.pad;
                                }) ||
                    (out && out->advisory == Advisory::CommitRefused))
            << kv.first << " (frozen) moved to a slot it did not commit to without COMMIT_REFUSED, seed " << seed
            << " step " << step << " advisory " << (out ? static_cast<int>(out->advisory) : -1) << " "
            << (out ? out->message : "");
        continue;
      }
      ++displaced_seen;
      const AssignmentOutput* out = find(s.outputs, kv.first);
      ASSERT_TRUE(out) << kv.first << " moved without an output, seed " << seed << " step " << step;
      EXPECT_EQ(out->advisory, Advisory::Displaced) << kv.first << ": " << out->message << ", seed " << seed
                                                    << " step " << step << (restarted ? " (restart)" : "")
                                                    << " before " << before.rta_s - now << " pad " << before.pad
                                                    << " committed " << before.committed << " after "
                                                    << it->second.rta_s - now << " pad " << it->second.pad
                                                    << " requested " << requested_now.count(kv.first)
                                                    << " E " << it->second.earliest_s - now << " L "
                                                    << it->second.latest_s - now;
      const std::string prefix = "displaced by committed ";
      ASSERT_EQ(out->message.rfind(prefix, 0), 0u) << out->message;
      const std::string by = out->message.substr(prefix.size(), out->message.find(';') == std::string::npos
                                                                    ? std::string::npos
                                                                    : out->message.find(';') - prefix.size());
      EXPECT_TRUE(committed_now.count(by)) << "displaced by " << by << ", who did not commit this step";
    }
    for (const auto& kv : next)
    {
      auto& h = held[kv.first];
      if (h.empty() || h.back().first != kv.second.rta_s || h.back().second != kv.second.pad)
        h.emplace_back(kv.second.rta_s, kv.second.pad);
    }
    current = next;
    now += chance(0.7) ? unit(rng) * 30.0 : 0.0;
  }
  EXPECT_GT(commits, 0);
  EXPECT_GT(restarts, 0);
  RecordProperty("restarts", restarts);
  RecordProperty("displaced", displaced_seen);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ArrivalManagerProperty, ::testing::Values(1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 9u, 10u));
