// WorkerPool: rendezvous ownership, membership timeout, takeover bookkeeping (seeded, parameterized).
#include <uam_trajopt/worker_pool.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

using uam_trajopt::AssignmentKey;
using uam_trajopt::rendezvousOwner;
using uam_trajopt::WorkerPool;
using uam_trajopt::WorkerPoolParams;

namespace
{
std::string workerName(int i)
{
  return i == 0 ? "/uam_trajopt" : "/uam_trajopt_" + std::to_string(i);
}

/// Random aircraft ids of the sim's style ("EH" + number), distinct.
std::vector<std::string> aircraftIds(std::mt19937& rng, int n)
{
  std::set<std::string> ids;
  std::uniform_int_distribution<int> number(0, 999999);
  while (static_cast<int>(ids.size()) < n)
    ids.insert("EH" + std::to_string(number(rng)));
  return {ids.begin(), ids.end()};
}

/// One pool per worker, all hearing each other at t = 0.
std::vector<WorkerPool> pools(int workers)
{
  std::vector<WorkerPool> p;
  for (int i = 0; i < workers; ++i)
    p.emplace_back(workerName(i));
  for (auto& pool : p)
    for (int j = 0; j < workers; ++j)
      pool.heard(workerName(j), 0.0);
  return p;
}

class WorkerPoolTest : public ::testing::TestWithParam<std::tuple<unsigned, int>>
{
protected:
  unsigned seed() const { return std::get<0>(GetParam()); }
  int workers() const { return std::get<1>(GetParam()); }
};
/// Takeover cases: at least two workers.
class WorkerPoolTakeoverTest : public WorkerPoolTest
{
};
}  // namespace

TEST(WorkerPoolHash, Fnv1a64MatchesTheReferenceValues)
{
  // FNV-1a 64 test vectors (Fowler, Noll, Vo; draft-eastlake-fnv)
  EXPECT_EQ(uam_trajopt::fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(uam_trajopt::fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(uam_trajopt::fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(WorkerPoolParams, BadValuesThrowNamingTheParameter)
{
  WorkerPoolParams p;
  p.heartbeat_period_s = 0.0;
  try
  {
    p.validate();
    FAIL() << "no exception";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("heartbeat_period_s"), std::string::npos) << e.what();
  }
  p = WorkerPoolParams();
  p.worker_timeout_s = 0.3;  // below the heartbeat period
  EXPECT_THROW(WorkerPool("/w", p), std::invalid_argument);
  EXPECT_NO_THROW(WorkerPoolParams().validate());
}

TEST_P(WorkerPoolTest, ExactlyOneLiveWorkerOwnsEachAircraft)
{
  std::mt19937 rng(seed());
  std::vector<WorkerPool> p = pools(workers());
  for (const std::string& id : aircraftIds(rng, 200))
  {
    int owners = 0;
    for (const auto& pool : p)
      owners += pool.owns(id, 1.0) ? 1 : 0;
    EXPECT_EQ(owners, 1) << id;
    // every worker names the same owner
    for (const auto& pool : p)
      EXPECT_EQ(pool.owner(id, 1.0), p[0].owner(id, 1.0)) << id;
  }
}

TEST_P(WorkerPoolTest, RemovingAWorkerMovesOnlyItsAircraft)
{
  std::mt19937 rng(seed());
  std::vector<std::string> all;
  for (int i = 0; i < workers(); ++i)
    all.push_back(workerName(i));
  const std::string removed = all[std::uniform_int_distribution<int>(0, workers() - 1)(rng)];
  std::vector<std::string> rest = all;
  rest.erase(std::find(rest.begin(), rest.end(), removed));
  int moved = 0;
  for (const std::string& id : aircraftIds(rng, 500))
  {
    const std::string before = rendezvousOwner(all, id), after = rendezvousOwner(rest, id);
    if (before == removed)
    {
      EXPECT_NE(after, removed);
      ++moved;
    }
    else
      EXPECT_EQ(after, before) << id << " moved although its owner stayed";
  }
  if (workers() > 1)
    EXPECT_GT(moved, 0);
}

TEST_P(WorkerPoolTakeoverTest, AfterTheTimeoutADeadWorkerOwnsNothing)
{
  std::mt19937 rng(seed());
  const int n = workers();
  WorkerPool survivor(workerName(0));
  const std::string dead = workerName(n - 1);
  const double timeout = survivor.params().worker_timeout_s;
  // everybody beats until t = 10 s, then `dead` falls silent; the others keep beating
  for (double t = 0.0; t <= 10.0; t += 0.5)
    for (int i = 0; i < n; ++i)
      survivor.heard(workerName(i), t);
  const std::vector<std::string> ids = aircraftIds(rng, 300);
  int owned_by_dead = 0;
  for (const auto& id : ids)
    owned_by_dead += survivor.owner(id, 10.0 + timeout) == dead ? 1 : 0;  // still live at the limit
  EXPECT_GT(owned_by_dead, 0);
  for (int i = 0; i + 1 < n; ++i)
    survivor.heard(workerName(i), 10.0 + timeout + 0.5);
  const double later = 10.0 + timeout + 0.5;
  const std::vector<std::string> live = survivor.liveWorkers(later);
  EXPECT_EQ(std::count(live.begin(), live.end(), dead), 0);
  EXPECT_EQ(static_cast<int>(live.size()), n - 1);
  for (const auto& id : ids)
    EXPECT_NE(survivor.owner(id, later), dead) << id;
}

TEST_P(WorkerPoolTakeoverTest, ToPlanAfterTakeoverListsExactlyTheDeadWorkersUnplannedAircraft)
{
  std::mt19937 rng(seed());
  const int n = workers();
  const double timeout = WorkerPoolParams().worker_timeout_s;
  std::vector<WorkerPool> p = pools(n);
  const std::vector<std::string> ids = aircraftIds(rng, 120);
  const int dead = std::uniform_int_distribution<int>(0, n - 1)(rng);
  std::bernoulli_distribution planned_before_death(0.5);
  std::set<std::string> expected_takeover;  // the dead worker's aircraft without a trajectory
  for (const auto& id : ids)
  {
    const AssignmentKey key{7, 3};
    for (auto& pool : p)
      pool.assignment(id, key, false);
    const std::string owner = p[0].owner(id, 0.0);
    const bool planned = owner != workerName(dead) || planned_before_death(rng);
    if (planned)
      for (auto& pool : p)
        pool.planned(id, key);  // everybody hears /uam/trajectories
    else
      expected_takeover.insert(id);
  }
  // before the death every plan is done or belongs to the dead worker
  for (int i = 0; i < n; ++i)
    if (i != dead)
      EXPECT_TRUE(p[i].toPlan(0.0).empty());
  // the others beat on, the dead one stays silent
  const double later = timeout + 1.0;
  for (auto& pool : p)
    for (int i = 0; i < n; ++i)
      if (i != dead)
        pool.heard(workerName(i), later);
  std::set<std::string> taken;
  for (int i = 0; i < n; ++i)
  {
    if (i == dead)
      continue;
    for (const auto& id : p[i].toPlan(later))
      EXPECT_TRUE(taken.insert(id).second) << id << " taken over twice";
  }
  EXPECT_EQ(taken, expected_takeover);
  // attempted aircraft are not listed again; a newer revision is
  const int survivor = dead == 0 ? 1 : 0;
  for (const auto& id : p[survivor].toPlan(later))
    p[survivor].attempted(id, AssignmentKey{7, 3});
  EXPECT_TRUE(p[survivor].toPlan(later).empty());
  for (const auto& id : ids)
    if (p[survivor].owns(id, later))
    {
      p[survivor].assignment(id, AssignmentKey{7, 4}, false);
      const auto again = p[survivor].toPlan(later);
      EXPECT_EQ(std::count(again.begin(), again.end(), id), 1);
      p[survivor].assignment(id, AssignmentKey{7, 2}, false);  // older: ignored
      AssignmentKey k;
      ASSERT_TRUE(p[survivor].latestAssignment(id, k));
      EXPECT_EQ(k, (AssignmentKey{7, 4}));
      p[survivor].assignment(id, AssignmentKey{7, 5}, true);  // withdrawn: nothing to plan
      const auto withdrawn = p[survivor].toPlan(later);
      EXPECT_EQ(std::count(withdrawn.begin(), withdrawn.end(), id), 0);
      break;
    }
}

TEST_P(WorkerPoolTest, LoadSpreadsEvenlyOver1000Aircraft)
{
  std::mt19937 rng(seed());
  const int n = workers();
  std::vector<std::string> all;
  for (int i = 0; i < n; ++i)
    all.push_back(workerName(i));
  std::map<std::string, int> count;
  const int aircraft = 1000;
  for (const auto& id : aircraftIds(rng, aircraft))
    ++count[rendezvousOwner(all, id)];
  // binomial(1000, 1/n): every worker within 5 standard deviations + 1 of the mean
  const double mean = static_cast<double>(aircraft) / n;
  const double tolerance = 5.0 * std::sqrt(aircraft * (1.0 / n) * (1.0 - 1.0 / n)) + 1.0;
  EXPECT_EQ(static_cast<int>(count.size()), n);
  for (const auto& c : count)
    EXPECT_NEAR(c.second, mean, tolerance) << c.first;
}

TEST(WorkerPool, MembershipChangeIsReportedOnceOnJoinAndOnTimeout)
{
  WorkerPool pool("/uam_trajopt");
  EXPECT_FALSE(pool.membershipChanged(0.0));  // alone, as constructed
  pool.heard("/uam_trajopt_1", 0.5);
  EXPECT_TRUE(pool.membershipChanged(0.6));
  EXPECT_FALSE(pool.membershipChanged(1.0));
  EXPECT_TRUE(pool.membershipChanged(0.5 + pool.params().worker_timeout_s + 0.1));
  EXPECT_EQ(pool.liveWorkers(10.0), std::vector<std::string>{"/uam_trajopt"});
  pool.heard("/uam_trajopt", 11.0);  // own heartbeats do not count twice
  EXPECT_EQ(pool.liveWorkers(11.0).size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(SeedsAndWorkerCounts, WorkerPoolTest,
                         ::testing::Combine(::testing::Values(1u, 42u, 2026u), ::testing::Values(1, 2, 3, 5, 8)));
INSTANTIATE_TEST_SUITE_P(SeedsAndWorkerCounts, WorkerPoolTakeoverTest,
                         ::testing::Combine(::testing::Values(1u, 42u, 2026u), ::testing::Values(2, 3, 5, 8)));

TEST(WorkerPool, ARestartedWorkerPlansWhatItOwnsAndNobodyPlanned)
{
  // a fresh pool (restart) learns the schedule and the trajectories of the other worker
  const std::vector<std::string> workers{"/uam_trajopt", "/uam_trajopt_1"};
  WorkerPool restarted(workers[0]);
  restarted.heard(workers[1], 100.0);
  std::mt19937 rng(7);
  std::set<std::string> expected;
  for (const auto& id : aircraftIds(rng, 60))
  {
    const AssignmentKey key{9, 2};
    restarted.assignment(id, key, false);
    const bool mine = rendezvousOwner(workers, id) == workers[0];
    if (!mine || id.back() % 2 == 0)
      restarted.planned(id, key);  // planned before the restart (by either worker)
    else
      expected.insert(id);
  }
  const auto listed = restarted.toPlan(100.5);
  EXPECT_EQ(std::set<std::string>(listed.begin(), listed.end()), expected);
  EXPECT_FALSE(expected.empty());
  // a trajectory for an older revision does not count
  const std::string id = *expected.begin();
  restarted.planned(id, AssignmentKey{9, 1});
  const auto still = restarted.toPlan(100.5);
  EXPECT_EQ(std::count(still.begin(), still.end(), id), 1);
}
