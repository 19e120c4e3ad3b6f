// Latest time from the battery (battery_policy.h, docs/scheduling.md "Latest time from the battery"):
// the choice of L(i) (battery / given / nominal), priority below the margin, LATE with the hold-or-divert
// advisory past a battery latest, the battery-blind policy, and the assessment cache. A fake provider
// stands in for the AssessArrival service.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "uam_scheduler/arrival_manager.h"
#include "uam_scheduler/battery_policy.h"

using namespace uam_scheduler;

namespace
{
constexpr double kNow_s = 1.7e9;   // a ROS time in 2023 [s]
constexpr double kTol_s = 1e-6;    // time tolerance [s] (double resolution at 1.7e9 s is 2.4e-7 s)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kWinglessDescent_s = 173.0;  // emergent separation behind a wingless leader [s]

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

ArrivalRequest update(const std::string& id, double eta_s, double state_of_charge = kNaN)
{
  ArrivalRequest r;
  r.aircraft_id = id;
  r.vehicle_type = "ehang184";
  r.vehicle_class = 0;
  r.action = RequestAction::Update;
  r.stamp_s = kNow_s;
  r.eta_s = eta_s;
  r.state_of_charge = state_of_charge;
  return r;
}

BatteryAssessment assessment(double latest_s, double margin_s, bool feasible = true)
{
  BatteryAssessment a;
  a.latest_arrival_s = latest_s;
  a.margin_s = margin_s;
  a.feasible = feasible;
  return a;
}

/// A fake battery: latest = the request's ETA + 300 s per 0.1 of SoC above 0.2, margin = 1000 s * (SoC - 0.2).
struct FakeBattery
{
  int calls = 0;
  std::optional<BatteryAssessment> operator()(const ArrivalRequest& r)
  {
    ++calls;
    return assessment(r.eta_s + 3000.0 * (r.state_of_charge - 0.2), 1000.0 * (r.state_of_charge - 0.2));
  }
};

ArrivalManagerParams params(bool battery_aware = true)
{
  ArrivalManagerParams p;
  p.freeze_horizon_s = 0.0;
  p.hysteresis.threshold_s = 0.0;
  p.battery.battery_aware = battery_aware;
  return p;
}

const AssignmentOutput* find(const std::vector<AssignmentOutput>& v, const std::string& id)
{
  for (const AssignmentOutput& a : v)
    if (a.aircraft_id == id)
      return &a;
  return nullptr;
}

/// Submits the requests (each with the fake's assessment attached), steps once, returns the outputs.
std::vector<AssignmentOutput> schedule(ArrivalManager& manager, std::vector<ArrivalRequest> requests, FakeBattery& fake)
{
  for (ArrivalRequest& r : requests)
  {
    attachBatteryAssessment(r, manager.params().battery, std::ref(fake));
    EXPECT_FALSE(manager.submit(r, kNow_s)) << r.aircraft_id;
  }
  return manager.step(kNow_s).outputs;
}
}  // namespace

TEST(BatteryPolicy, BadValuesAreNamed)
{
  BatteryPolicy p;
  EXPECT_NO_THROW(p.validate());
  for (double bad : { -1.0, kNaN, std::numeric_limits<double>::infinity() })
  {
    p.priority_margin_s = bad;
    try
    {
      p.validate();
      ADD_FAILURE() << "accepted priority_margin_s " << bad;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_TRUE(contains(e.what(), "priority_margin_s")) << e.what();
    }
    ArrivalManagerParams mp;
    mp.battery = p;
    EXPECT_THROW(ArrivalManager(mp, 1), std::invalid_argument);
  }
  AssessmentCacheRule rule;
  rule.soc_tolerance = -0.1;
  EXPECT_THROW(BatteryAssessmentCache{ rule }, std::invalid_argument);
}

TEST(BatteryPolicy, DecideLatestSources)
{
  const BatteryPolicy aware;
  const double nominal = kNow_s + 1000.0;
  // No assessment: a given latest, else the nominal one.
  LatestDecision d = decideLatest(aware, kNaN, nominal, std::nullopt);
  EXPECT_EQ(d.source, LatestSource::Nominal);
  EXPECT_EQ(d.latest_s, nominal);
  EXPECT_TRUE(std::isnan(d.battery_margin_s));
  EXPECT_FALSE(d.priority);
  d = decideLatest(aware, kNow_s + 700.0, nominal, std::nullopt);
  EXPECT_EQ(d.source, LatestSource::Given);
  EXPECT_EQ(d.latest_s, kNow_s + 700.0);

  // The battery's latest, with its margin.
  d = decideLatest(aware, kNaN, nominal, assessment(kNow_s + 1500.0, 400.0));
  EXPECT_EQ(d.source, LatestSource::Battery);
  EXPECT_EQ(d.latest_s, kNow_s + 1500.0);
  EXPECT_EQ(d.battery_margin_s, 400.0);
  EXPECT_FALSE(d.priority);
  EXPECT_EQ(d.note, "");

  // With a given latest: the earlier of the two, said in the note.
  d = decideLatest(aware, kNow_s + 1600.0, nominal, assessment(kNow_s + 1500.0, 400.0));
  EXPECT_EQ(d.source, LatestSource::Battery);
  EXPECT_EQ(d.latest_s, kNow_s + 1500.0);
  EXPECT_TRUE(contains(d.note, "battery's")) << d.note;
  d = decideLatest(aware, kNow_s + 1500.0, nominal, assessment(kNow_s + 1500.0, 400.0));  // equal: the battery's
  EXPECT_EQ(d.source, LatestSource::Battery);
  EXPECT_EQ(d.note, "");
  d = decideLatest(aware, kNow_s + 1400.0, nominal, assessment(kNow_s + 1500.0, 400.0));
  EXPECT_EQ(d.source, LatestSource::Given);
  EXPECT_EQ(d.latest_s, kNow_s + 1400.0);
  EXPECT_TRUE(std::isnan(d.battery_margin_s));
  EXPECT_TRUE(contains(d.note, "earlier than the battery's")) << d.note;

  // Priority strictly below the margin threshold (120 s); a NaN margin counts as 0.
  EXPECT_TRUE(decideLatest(aware, kNaN, nominal, assessment(kNow_s + 900.0, 119.9)).priority);
  EXPECT_FALSE(decideLatest(aware, kNaN, nominal, assessment(kNow_s + 900.0, 120.0)).priority);
  d = decideLatest(aware, kNaN, nominal, assessment(kNow_s + 900.0, kNaN));
  EXPECT_TRUE(d.priority);
  EXPECT_EQ(d.battery_margin_s, 0.0);
  // A priority from the battery holds even when the given latest is the earlier one.
  EXPECT_TRUE(decideLatest(aware, kNow_s + 800.0, nominal, assessment(kNow_s + 900.0, 10.0)).priority);

  // An unusable assessment falls back, saying so.
  d = decideLatest(aware, kNaN, nominal, assessment(5e9, 400.0));
  EXPECT_EQ(d.source, LatestSource::Nominal);
  EXPECT_TRUE(contains(d.note, "unusable")) << d.note;

  // Battery-blind: the assessment is ignored entirely.
  BatteryPolicy blind;
  blind.battery_aware = false;
  d = decideLatest(blind, kNaN, nominal, assessment(kNow_s + 200.0, 0.0));
  EXPECT_EQ(d.source, LatestSource::Nominal);
  EXPECT_EQ(d.latest_s, nominal);
  EXPECT_FALSE(d.priority);
  EXPECT_EQ(d.note, "");
}

TEST(BatteryPolicy, AssessmentOnlyForKnownStateOfCharge)
{
  FakeBattery fake;
  const BatteryPolicy aware;
  for (double unknown : { kNaN, 0.0, -0.1, 1.2 })
  {
    ArrivalRequest r = update("a", kNow_s + 600.0, unknown);
    EXPECT_FALSE(attachBatteryAssessment(r, aware, std::ref(fake))) << unknown;
    EXPECT_FALSE(r.battery.has_value());
  }
  ArrivalRequest withdraw = update("a", kNow_s + 600.0, 0.5);
  withdraw.action = RequestAction::Withdraw;
  EXPECT_FALSE(attachBatteryAssessment(withdraw, aware, std::ref(fake)));
  EXPECT_EQ(fake.calls, 0);

  ArrivalRequest r = update("a", kNow_s + 600.0, 0.5);
  EXPECT_TRUE(attachBatteryAssessment(r, aware, std::ref(fake)));
  EXPECT_EQ(fake.calls, 1);
  ASSERT_TRUE(r.battery.has_value());
  EXPECT_NEAR(r.battery->latest_arrival_s, kNow_s + 600.0 + 900.0, kTol_s);

  BatteryPolicy blind;
  blind.battery_aware = false;
  EXPECT_FALSE(attachBatteryAssessment(r, blind, std::ref(fake)));
  EXPECT_FALSE(r.battery.has_value()) << "cleared";
  EXPECT_EQ(fake.calls, 1);
}

TEST(BatteryPolicy, AssignmentCarriesBatteryGivenAndNominalSources)
{
  FakeBattery fake;
  ArrivalManager manager(params(), 1);
  ArrivalRequest given = update("given", kNow_s + 2000.0);
  given.latest_s = kNow_s + 2500.0;
  ArrivalRequest both = update("both", kNow_s + 3000.0, 0.6);  // battery latest eta + 1200 s
  both.latest_s = kNow_s + 3000.0 + 1100.0;
  const std::vector<AssignmentOutput> out = schedule(
      manager, { update("battery", kNow_s + 600.0, 0.6), given, update("nominal", kNow_s + 1200.0), both }, fake);
  EXPECT_EQ(fake.calls, 2);

  const AssignmentOutput* b = find(out, "battery");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->latest_source, LatestSource::Battery);
  EXPECT_NEAR(b->latest_s, kNow_s + 600.0 + 1200.0, kTol_s);
  EXPECT_NEAR(b->battery_margin_s, 400.0, kTol_s);
  EXPECT_FALSE(b->priority);
  EXPECT_EQ(b->status, AnswerStatus::Scheduled);

  const AssignmentOutput* g = find(out, "given");
  ASSERT_TRUE(g);
  EXPECT_EQ(g->latest_source, LatestSource::Given);
  EXPECT_NEAR(g->latest_s, kNow_s + 2500.0, kTol_s);
  EXPECT_TRUE(std::isnan(g->battery_margin_s));

  const AssignmentOutput* n = find(out, "nominal");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->latest_source, LatestSource::Nominal);
  EXPECT_GE(n->latest_s, kNow_s + 1200.0 + 900.0 - kTol_s);  // ETA + U[900, 1200] s
  EXPECT_LE(n->latest_s, kNow_s + 1200.0 + 1200.0 + kTol_s);
  EXPECT_TRUE(std::isnan(n->battery_margin_s));

  const AssignmentOutput* m = find(out, "both");  // the given latest is the earlier one
  ASSERT_TRUE(m);
  EXPECT_EQ(m->latest_source, LatestSource::Given);
  EXPECT_NEAR(m->latest_s, kNow_s + 4100.0, kTol_s);
  EXPECT_TRUE(contains(m->message, "earlier than the battery's")) << m->message;
}

TEST(BatteryPolicy, SmallMarginIsScheduledAsPriority)
{
  // "low" announces its ETA 30 s after "first"; its margin (60 s < 120 s) makes it a priority arrival,
  // which lands first: at its earliest time, "first" one wingless separation (173 s) behind it.
  for (const bool aware : { true, false })
  {
    FakeBattery fake;
    ArrivalManager manager(params(aware), 1);
    ArrivalRequest first = update("first", kNow_s + 600.0, 0.9);
    first.earliest_s = kNow_s + 600.0;
    ArrivalRequest low = update("low", kNow_s + 630.0, 0.26);  // margin 1000 s * 0.06 = 60 s
    low.earliest_s = kNow_s + 630.0;
    const std::vector<AssignmentOutput> out = schedule(manager, { first, low }, fake);
    const AssignmentOutput* f = find(out, "first");
    const AssignmentOutput* l = find(out, "low");
    ASSERT_TRUE(f && l);
    if (aware)
    {
      EXPECT_TRUE(l->priority);
      EXPECT_FALSE(f->priority);
      EXPECT_NEAR(l->battery_margin_s, 60.0, kTol_s);
      EXPECT_TRUE(contains(l->message, "priority: battery margin")) << l->message;
      EXPECT_EQ(l->sequence_position, 1u);
      EXPECT_NEAR(l->rta_s, kNow_s + 630.0, kTol_s);
      EXPECT_NEAR(f->rta_s, kNow_s + 630.0 + kWinglessDescent_s, kTol_s);
    }
    else
    {  // battery-blind: FCFS order, nothing from the battery
      EXPECT_EQ(fake.calls, 0);
      EXPECT_FALSE(l->priority);
      EXPECT_EQ(l->latest_source, LatestSource::Nominal);
      EXPECT_EQ(f->sequence_position, 1u);
      EXPECT_NEAR(f->rta_s, kNow_s + 600.0, kTol_s);
      EXPECT_NEAR(l->rta_s, kNow_s + 600.0 + kWinglessDescent_s, kTol_s);
    }
  }
}

TEST(BatteryPolicy, RtaPastTheBatteryLatestIsLateWithHoldOrDivert)
{
  FakeBattery fake;
  ArrivalManager manager(params(), 1);
  // A commit holds kNow + 300 s; "tight" (earliest kNow + 300 s, battery latest kNow + 350 s) cannot land
  // before it (it would need kNow + 127 s) and is pushed to kNow + 473 s, 123 s past its battery latest.
  ArrivalRequest holder = update("holder", kNow_s + 300.0);
  holder.action = RequestAction::Commit;
  holder.slot_rta_s = kNow_s + 300.0;
  ASSERT_FALSE(manager.submit(holder, kNow_s));
  manager.step(kNow_s);
  ArrivalRequest tight = update("tight", kNow_s + 300.0, 0.5);
  tight.earliest_s = kNow_s + 300.0;
  tight.battery = assessment(kNow_s + 350.0, 50.0);
  ASSERT_FALSE(manager.submit(tight, kNow_s));
  const StepResult step = manager.step(kNow_s);
  const AssignmentOutput* t = find(step.outputs, "tight");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->status, AnswerStatus::Late);
  EXPECT_EQ(t->advisory, Advisory::HoldOrDivert);
  EXPECT_EQ(t->latest_source, LatestSource::Battery);
  EXPECT_TRUE(t->priority);
  EXPECT_NEAR(t->rta_s, kNow_s + 300.0 + kWinglessDescent_s, kTol_s);
  EXPECT_NEAR(t->latest_s, kNow_s + 350.0, kTol_s);
  EXPECT_NEAR(t->lateness_s, t->rta_s - t->latest_s, kTol_s);
  EXPECT_NEAR(t->lateness_s, 123.0, kTol_s);
  EXPECT_TRUE(contains(t->message, "battery")) << t->message;
  EXPECT_TRUE(contains(t->message, "hold or divert")) << t->message;
  EXPECT_EQ(step.num_late, 1);
  EXPECT_EQ(manager.lateCount(), 1);
}

TEST(BatteryPolicy, NoFeasibleArrivalIsLateAtOnceNotRejected)
{
  ArrivalManager manager(params(), 1);
  ArrivalRequest r = update("empty", kNow_s + 600.0, 0.21);
  r.battery = assessment(kNow_s, 0.0, false);  // latest = now: not even the earliest arrival is feasible
  r.battery->message = "P_success 0.2 < 0.95 at the earliest";
  ASSERT_FALSE(manager.submit(r, kNow_s));
  const StepResult step = manager.step(kNow_s);
  const AssignmentOutput* e = find(step.outputs, "empty");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->status, AnswerStatus::Late);
  EXPECT_EQ(e->advisory, Advisory::HoldOrDivert);
  EXPECT_EQ(e->latest_source, LatestSource::Battery);
  EXPECT_NEAR(e->latest_s, kNow_s, kTol_s);
  EXPECT_NEAR(e->lateness_s, e->rta_s - kNow_s, kTol_s);
  EXPECT_GT(e->lateness_s, 0.0);
  EXPECT_TRUE(e->priority);
  EXPECT_EQ(e->battery_margin_s, 0.0);
  EXPECT_TRUE(contains(e->message, "battery: no feasible arrival")) << e->message;
}

TEST(BatteryPolicy, BatteryBlindIgnoresStateOfCharge)
{
  // The same request with an attached assessment that would make it LATE: battery-blind schedules it
  // on the nominal latest.
  ArrivalManager manager(params(false), 1);
  ArrivalRequest r = update("blind", kNow_s + 600.0, 0.21);
  r.battery = assessment(kNow_s, 0.0, false);
  ASSERT_FALSE(manager.submit(r, kNow_s));
  const AssignmentOutput* b = find(manager.step(kNow_s).outputs, "blind");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->status, AnswerStatus::Scheduled);
  EXPECT_EQ(b->advisory, Advisory::None);
  EXPECT_EQ(b->latest_source, LatestSource::Nominal);
  EXPECT_FALSE(b->priority);
  EXPECT_TRUE(std::isnan(b->battery_margin_s));
  EXPECT_GE(b->latest_s, kNow_s + 600.0 + 900.0 - kTol_s);
  EXPECT_EQ(b->message, "");
}

TEST(BatteryPolicy, StateOfChargeOutsideTheUnitIntervalIsNotAssessed)
{
  // A pack past its end of discharge may report a SoC below 0: scheduled on the nominal latest, said so.
  FakeBattery fake;
  ArrivalManager manager(params(), 1);
  const std::vector<AssignmentOutput> out =
      schedule(manager, { update("below", kNow_s + 600.0, -0.2), update("above", kNow_s + 3000.0, 1.5) }, fake);
  EXPECT_EQ(fake.calls, 0);
  for (const char* id : { "below", "above" })
  {
    const AssignmentOutput* a = find(out, id);
    ASSERT_TRUE(a) << id;
    EXPECT_EQ(a->status, AnswerStatus::Scheduled) << id;
    EXPECT_EQ(a->latest_source, LatestSource::Nominal) << id;
    EXPECT_TRUE(contains(a->message, "outside (0, 1]: not assessed")) << a->message;
  }
  const std::optional<AssignmentOutput> r =
      manager.submit(update("x", kNow_s + 600.0, std::numeric_limits<double>::infinity()), kNow_s);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, AnswerStatus::Rejected);
  EXPECT_TRUE(contains(r->message, "state_of_charge")) << r->message;
  EXPECT_FALSE(manager.submit(update("unknown", kNow_s + 6000.0, 0.0), kNow_s)) << "0 = unknown";
  const AssignmentOutput* u = find(manager.step(kNow_s).outputs, "unknown");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->latest_source, LatestSource::Nominal);
  EXPECT_EQ(u->message, "") << "0: unknown, nothing to say";
}

TEST(BatteryPolicy, CacheReusesAnAssessmentForALittleChangedState)
{
  BatteryAssessmentCache cache;  // SoC within 0.002, distance within 200 m
  const AssessedState s{ "ehang184", 0.50, 15000.0 };
  EXPECT_FALSE(cache.find("a", s));
  cache.store("a", s, assessment(kNow_s + 900.0, 300.0));
  ASSERT_TRUE(cache.find("a", AssessedState{ "ehang184", 0.5019, 15199.0 }));
  EXPECT_EQ(cache.find("a", s)->latest_arrival_s, kNow_s + 900.0);
  EXPECT_FALSE(cache.find("a", AssessedState{ "ehang184", 0.4979, 15000.0 }));
  EXPECT_FALSE(cache.find("a", AssessedState{ "ehang184", 0.50, 15201.0 }));
  EXPECT_FALSE(cache.find("a", AssessedState{ "vahana", 0.50, 15000.0 }));
  // an onboard estimate whose std moved by more than the SoC tolerance asks again
  EXPECT_TRUE(cache.find("a", AssessedState{ "ehang184", 0.50, 15000.0, 0.0019 }));
  EXPECT_FALSE(cache.find("a", AssessedState{ "ehang184", 0.50, 15000.0, 0.0021 }));
  EXPECT_FALSE(cache.find("b", s));
  cache.store("a", AssessedState{ "ehang184", 0.40, 12000.0 }, assessment(kNow_s + 700.0, 100.0));
  EXPECT_FALSE(cache.find("a", s)) << "replaced by the newer state";
  cache.store("b", s, assessment(kNow_s + 800.0, 100.0));
  cache.retain([](const std::string& id) { return id == "b"; });
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_TRUE(cache.find("b", s));
}
