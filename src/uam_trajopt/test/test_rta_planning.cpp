// RtaPlanningMemory (rta_planning.h): which RTA assignments a trajectory worker plans, and its warm starts.
#include <gtest/gtest.h>

#include <uam_trajopt/rta_planning.h>

using uam_trajopt::RtaPlanningMemory;
using uam_trajopt::TrajectoryResult;

TEST(RtaPlanningMemory, SameArrivalIsPlannedOnce)
{
  RtaPlanningMemory m;
  EXPECT_TRUE(m.claim("A", 1500.0));
  EXPECT_FALSE(m.claim("A", 1500.0 + 0.49));  // within kSameArrival_s = 0.5 s: unchanged
  EXPECT_TRUE(m.claim("A", 1500.0 + 0.51));   // now the planned arrival is 1500.51
  EXPECT_FALSE(m.claim("A", 1500.9));
  EXPECT_TRUE(m.claim("B", 1500.0));          // per aircraft
}

TEST(RtaPlanningMemory, ReleaseForgetsOnlyTheSameArrival)
{
  RtaPlanningMemory m;
  EXPECT_TRUE(m.claim("A", 1500.0));
  m.release("A", 1600.0);  // another arrival: the claim of 1500 stays
  EXPECT_FALSE(m.claim("A", 1500.0));
  m.release("A", 1500.0);  // the failed solve of 1500: a later assignment with it is planned again
  EXPECT_TRUE(m.claim("A", 1500.0));
}

TEST(RtaPlanningMemory, RemembersTheLastSolutionWithoutItsProfile)
{
  RtaPlanningMemory m;
  EXPECT_EQ(m.warmStart("A"), nullptr);
  TrajectoryResult r;
  r.energy_J = 2.5e7;
  r.profile.resize(3);
  m.remember("A", r);
  m.remember("", r);  // no aircraft: nothing kept
  const auto kept = m.warmStart("A");
  ASSERT_NE(kept, nullptr);
  EXPECT_DOUBLE_EQ(kept->energy_J, 2.5e7);
  EXPECT_TRUE(kept->profile.empty());
  EXPECT_EQ(m.warmStart(""), nullptr);
  EXPECT_EQ(m.warmStart("B"), nullptr);
}
