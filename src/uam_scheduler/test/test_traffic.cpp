// The Poisson arrival process (traffic.h), shared by the scheduler's instances and uam_sim's airways.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "uam_scheduler/traffic.h"

using namespace uam_scheduler;

namespace
{
PoissonProcess window(double start_s, double end_s, int count, double rate_per_hour)
{
  PoissonProcess p;
  p.start_s = start_s;
  p.end_s = end_s;
  p.count = count;
  p.rate_per_hour = rate_per_hour;
  return p;
}
}  // namespace

// Count mode: exactly `count` times, sorted, inside [start, end); same generator state, same times.
TEST(PoissonProcess, CountModeGivesExactCountSortedInWindow)
{
  std::mt19937_64 rng(5), again(5);
  const std::vector<double> t = poissonArrivalTimes(window(100.0, 3700.0, 7, 0.0), rng);
  ASSERT_EQ(t.size(), 7u);
  for (size_t i = 0; i < t.size(); ++i)
  {
    EXPECT_GE(t[i], 100.0);
    EXPECT_LT(t[i], 3700.0);
    if (i)
      EXPECT_LE(t[i - 1], t[i]);
  }
  EXPECT_EQ(poissonArrivalTimes(window(100.0, 3700.0, 7, 0.0), again), t);
}

// Rate mode over 200 seeds x 2 airways x 1 h at 30/h (the generators uam_sim seeds per airway:
// std::mt19937_64 with {seed, airway index}): mean count per airway-hour 30, standard error of the
// mean sqrt(30/400) = 0.27, tolerance 1.0 (about 3.7 standard errors); exponential gaps on the second
// airway: coefficient of variation 1 (tolerance 0.1), mean 3600/30 s, slightly below as the window
// truncates the gaps (tolerance 8 s).
TEST(PoissonProcess, RateModeMatchesOnAverageWithExponentialGaps)
{
  double total = 0.0, gap_sum = 0.0, gap_sq = 0.0;
  int gaps = 0;
  for (uint32_t seed = 1; seed <= 200; ++seed)
    for (uint32_t airway = 0; airway < 2; ++airway)
    {
      std::seed_seq seq{ seed, airway };
      std::mt19937_64 rng(seq);
      const std::vector<double> t = poissonArrivalTimes(window(100.0, 3700.0, 0, 30.0), rng);
      total += t.size();
      for (size_t i = 1; airway == 1 && i < t.size(); ++i)
      {
        gap_sum += t[i] - t[i - 1];
        gap_sq += std::pow(t[i] - t[i - 1], 2);
        ++gaps;
      }
      for (double x : t)
      {
        EXPECT_GE(x, 100.0);
        EXPECT_LT(x, 3700.0);
      }
    }
  EXPECT_NEAR(total / 400.0, 30.0, 1.0);
  const double mean = gap_sum / gaps, var = gap_sq / gaps - mean * mean;
  EXPECT_NEAR(std::sqrt(var) / mean, 1.0, 0.1);
  EXPECT_NEAR(mean, 120.0, 8.0);
}

// The scheduler's instances take their ETAs from the same process (count mode on [0, window],
// std::mt19937 seeded with the seed), bit for bit.
TEST(PoissonProcess, SchedulingInstancesUseTheProcess)
{
  TrafficSettings s;
  s.count = 25;
  s.window_s = 1800.0;
  s.seed = 9;
  const std::vector<Arrival> arrivals = generatePoissonTraffic(s);
  std::mt19937 rng(9);
  const std::vector<double> etas = poissonArrivalTimes(window(0.0, 1800.0, 25, 0.0), rng);
  ASSERT_EQ(arrivals.size(), etas.size());
  for (size_t i = 0; i < etas.size(); ++i)
    EXPECT_EQ(arrivals[i].eta_s, etas[i]) << i;
}

// Bad processes are errors, not empty traffic; neither count nor rate gives no arrivals.
TEST(PoissonProcess, BadInputIsAnError)
{
  std::mt19937 rng(1);
  EXPECT_THROW(poissonArrivalTimes(window(0.0, 100.0, -1, 0.0), rng), InputError);
  EXPECT_THROW(poissonArrivalTimes(window(0.0, 100.0, 0, -3.0), rng), InputError);
  EXPECT_THROW(poissonArrivalTimes(window(50.0, 50.0, 3, 0.0), rng), InputError);
  EXPECT_TRUE(poissonArrivalTimes(window(0.0, 100.0, 0, 0.0), rng).empty());
}
