// The scheduling-method registry: the built-in table, aliases, unknown names, and solve() dispatching by name.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "uam_scheduler/io.h"
#include "uam_scheduler/scheduling_methods.h"

using namespace uam_scheduler;

TEST(SchedulingMethods, ListsTheBuiltinMethodsInOrder)
{
  ASSERT_EQ(schedulingMethods().size(), 4u);
  EXPECT_EQ(schedulingMethodNames(), "fcfs, ils-ta, ils-milp, exact");
  for (const SchedulingMethod& m : schedulingMethods())
  {
    EXPECT_TRUE(static_cast<bool>(m.solve)) << m.name;
    EXPECT_FALSE(m.summary.empty()) << m.name;
  }
  EXPECT_TRUE(findSchedulingMethod("ils-ta")->uses_window_k);
  EXPECT_TRUE(findSchedulingMethod("ils-milp")->uses_window_k);
  EXPECT_FALSE(findSchedulingMethod("fcfs")->uses_window_k);
  EXPECT_FALSE(findSchedulingMethod("exact")->uses_window_k);
}

TEST(SchedulingMethods, AliasesResolveToTheRegistryName)
{
  EXPECT_EQ(parseMethod("ils"), Method::IlsTa);
  EXPECT_EQ(parseMethod("ils_ta"), Method::IlsTa);
  EXPECT_EQ(parseMethod("ils_milp"), Method::IlsMilp);
  EXPECT_EQ(toString(parseMethod("exact")), "exact");
  EXPECT_EQ(SolverOptions().method, Method::IlsTa);
}

TEST(SchedulingMethods, UnknownNameListsTheRegisteredOnes)
{
  try
  {
    parseMethod("fastest");
    FAIL() << "no exception";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("unknown method 'fastest' (expected one of fcfs, ils-ta, ils-milp, exact)"),
              std::string::npos)
        << e.what();
  }
  Problem p = buildProblem(readArrivalsCsvFile(std::string(UAM_TEST_DATA_DIR) + "/emergent_12.csv"), SeparationRules());
  SolverOptions o;
  o.method = Method{ "fastest" };
  EXPECT_THROW(solve(p, o), InputError);
}

// solve() runs the registered function of the named method: each gives the schedule its own solveX() gives.
TEST(SchedulingMethods, SolveDispatchesByName)
{
  const Problem p =
      buildProblem(readArrivalsCsvFile(std::string(UAM_TEST_DATA_DIR) + "/emergent_12.csv"), SeparationRules());
  for (const SchedulingMethod& m : schedulingMethods())
  {
    SolverOptions o;
    o.method = Method{ m.name };
    const Schedule via_solve = solve(p, o);
    const Schedule direct = m.solve(p, o);
    EXPECT_DOUBLE_EQ(via_solve.makespan_s, direct.makespan_s) << m.name;
    ASSERT_EQ(via_solve.assignments.size(), direct.assignments.size()) << m.name;
  }
  SolverOptions fcfs;
  fcfs.method = Method::Fcfs;
  EXPECT_DOUBLE_EQ(solve(p, fcfs).makespan_s, solveFcfs(p, fcfs.objective).makespan_s);
}
