// MultifrontalLdl against dense linear algebra, and as Ipopt's linear solver.
#include <gtest/gtest.h>
#include <uam_trajopt/ipopt_linear_solver.h>
#include <uam_trajopt/multifrontal_ldl.h>
#include <uam_trajopt/standard_problems.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <thread>
#include <tuple>

namespace
{
using namespace uam_trajopt;

/// A matrix as triplets (both triangles and duplicates allowed) and its dense twin.
struct Triplets
{
  int n = 0;
  std::vector<int> row, col;
  std::vector<double> value;
  void add(int i, int j, double v)
  {
    row.push_back(i);
    col.push_back(j);
    value.push_back(v);
  }
  Eigen::MatrixXd dense() const
  {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (size_t k = 0; k < row.size(); ++k)
    {
      A(row[k], col[k]) += value[k];
      if (row[k] != col[k])
        A(col[k], row[k]) += value[k];
    }
    return A;
  }
};

/// A KKT matrix like Ipopt's: [H + Sigma, J^T; J, -delta I] with H sparse, symmetric and
/// indefinite, J sparse with a banded (collocation-like) pattern plus one dense column (a phase
/// duration), every entry of the constraint diagonal present (zero when delta = 0).
Triplets kktMatrix(unsigned seed, int nx, int nc, double delta, double sigma)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Triplets t;
  t.n = nx + nc;
  for (int i = 0; i < nx; ++i)
  {
    t.add(i, i, sigma + uni(rng));  // indefinite when sigma < 1
    for (int j = i + 1; j < std::min(nx, i + 4); ++j)
      if (uni(rng) > 0.0)
        (uni(rng) > 0.0 ? t.add(i, j, uni(rng)) : t.add(j, i, uni(rng)));  // either triangle
  }
  for (int c = 0; c < nc; ++c)
  {
    const int first = (c * (nx - 6)) / std::max(1, nc - 1);
    for (int j = first; j < first + 6 && j < nx; ++j)
      if (j == first || uni(rng) > -0.3)
        t.add(nx + c, j, uni(rng));
    t.add(nx + c, nx - 1, 0.5 * uni(rng));  // dense column
    t.add(nx + c, nx + c, -delta);
  }
  t.add(0, 0, 0.25);  // a duplicate, summed
  return t;
}

int negativeEigenvalues(const Eigen::MatrixXd& A)
{
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  return static_cast<int>((es.eigenvalues().array() < 0.0).count());
}

/// (seed, pivot threshold u)
class RandomKkt : public ::testing::TestWithParam<std::tuple<unsigned, double>>
{
};

// Inertia equal to the dense eigenvalues' signs, and the solve accurate to a relative residual of
// 1e-10, over seeds and pivot thresholds (Ipopt's 1e-8 up to 0.5, where most fronts need 2x2
// pivots and delays), with delta = 0 (zero constraint diagonal), for several refactorizations of
// one pattern as Ipopt does them.
TEST_P(RandomKkt, InertiaAndSolveMatchDenseAlgebra)
{
  const unsigned seed = std::get<0>(GetParam());
  const double u = std::get<1>(GetParam());
  MultifrontalLdl ldl;
  bool analysed = false;
  for (const double sigma : {0.2, 2.0, -0.5})
  {
    const Triplets t = kktMatrix(seed, 60, 25, 0.0, sigma);
    if (!analysed)
      ldl.analyse(t.n, t.row, t.col);
    analysed = true;
    const Eigen::MatrixXd A = t.dense();
    ASSERT_EQ(ldl.factorize(t.value.data(), u), MultifrontalLdl::Status::Ok) << "seed " << seed;
    EXPECT_EQ(ldl.rank(), t.n);
    EXPECT_EQ(ldl.negativeEigenvalues(), negativeEigenvalues(A)) << "seed " << seed << " sigma " << sigma;
    std::mt19937 rng(seed + 1);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    Eigen::VectorXd b(t.n);
    for (int i = 0; i < t.n; ++i)
      b(i) = uni(rng);
    Eigen::VectorXd x = b;
    ldl.solve(x.data());
    const double residual = (A * x - b).norm() / (A.norm() * x.norm() + b.norm());
    EXPECT_LT(residual, 1e-10) << "seed " << seed << " sigma " << sigma;
  }
}

INSTANTIATE_TEST_SUITE_P(SeedsAndThresholds, RandomKkt,
                         ::testing::Combine(::testing::Values(1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u),
                                            ::testing::Values(1e-8, 0.1, 0.5)));

// The strict threshold does exercise the 2x2 pivots and the delays (else the test above would
// not test them).
TEST(MultifrontalLdl, StrictThresholdUsesTwoByTwoPivotsAndDelays)
{
  int two_by_two = 0, delayed = 0;
  for (unsigned seed = 1; seed <= 8; ++seed)
  {
    const Triplets t = kktMatrix(seed, 60, 25, 0.0, -0.5);
    MultifrontalLdl ldl;
    ldl.analyse(t.n, t.row, t.col);
    ASSERT_EQ(ldl.factorize(t.value.data(), 0.5), MultifrontalLdl::Status::Ok);
    two_by_two += ldl.twoByTwoPivots();
    delayed += ldl.delayedPivots();
  }
  EXPECT_GT(two_by_two, 0);
  EXPECT_GT(delayed, 0);
}

// A KKT matrix scaled by D = diag(10^U(-4, 4)) (Ipopt's barrier terms span that much): with the
// pivot tolerance Ipopt raises to (1e-4) the equilibration keeps the fronts as small as for the
// unscaled matrix (unscaled, most pivots were delayed into one root front), the inertia right
// and the solve accurate to 1e-10 relative residual.
TEST(MultifrontalLdl, BadlyScaledMatrixKeepsItsFronts)
{
  for (unsigned seed = 1; seed <= 4; ++seed)
  {
    Triplets t = kktMatrix(seed, 60, 25, 0.0, 0.2);
    MultifrontalLdl plain;
    plain.analyse(t.n, t.row, t.col);
    ASSERT_EQ(plain.factorize(t.value.data(), 1e-4), MultifrontalLdl::Status::Ok);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> exponent(-4.0, 4.0);
    std::vector<double> d(t.n);
    for (double& di : d)
      di = std::pow(10.0, exponent(rng));
    for (size_t k = 0; k < t.value.size(); ++k)
      t.value[k] *= d[t.row[k]] * d[t.col[k]];
    MultifrontalLdl ldl;
    ldl.analyse(t.n, t.row, t.col);
    ASSERT_EQ(ldl.factorize(t.value.data(), 1e-4), MultifrontalLdl::Status::Ok) << "seed " << seed;
    EXPECT_LE(ldl.largestFront(), plain.largestFront() + 4) << "seed " << seed;
    const Eigen::MatrixXd A = t.dense();
    EXPECT_EQ(ldl.negativeEigenvalues(), negativeEigenvalues(A)) << "seed " << seed;
    Eigen::VectorXd b = Eigen::VectorXd::Ones(t.n), x = b;
    ldl.solve(x.data());
    EXPECT_LT((A * x - b).norm() / (A.norm() * x.norm() + b.norm()), 1e-10) << "seed " << seed;
  }
}

// [[0, 1], [1, 0]]: no 1x1 pivot exists, one 2x2 pivot; inertia (1, 1).
TEST(MultifrontalLdl, TwoByTwoPivotOfAZeroDiagonal)
{
  MultifrontalLdl ldl;
  ldl.analyse(2, {0, 1, 1}, {0, 0, 1});
  const double values[] = {0.0, 1.0, 0.0};
  ASSERT_EQ(ldl.factorize(values, 0.1), MultifrontalLdl::Status::Ok);
  EXPECT_EQ(ldl.negativeEigenvalues(), 1);
  double b[] = {2.0, 3.0};  // x = (3, 2)
  ldl.solve(b);
  EXPECT_NEAR(b[0], 3.0, 1e-14);
  EXPECT_NEAR(b[1], 2.0, 1e-14);
}

// A zero row: singular, reported with the rank, not a crash or a division by zero.
TEST(MultifrontalLdl, ReportsASingularMatrix)
{
  MultifrontalLdl ldl;
  ldl.analyse(3, {0, 1, 2, 1}, {0, 1, 2, 0});
  const double values[] = {1.0, 2.0, 0.0, 0.5};
  EXPECT_EQ(ldl.factorize(values, 1e-8), MultifrontalLdl::Status::Singular);
  EXPECT_LT(ldl.rank(), 3);
}

// An arrow matrix (one dense row, AMD's rule) is ordered last and still factorized exactly.
TEST(MultifrontalLdl, DenseRowOrderedLast)
{
  const int n = 400;
  Triplets t;
  t.n = n;
  for (int i = 0; i < n - 1; ++i)
  {
    t.add(i, i, i % 3 == 0 ? -2.0 : 3.0);
    t.add(n - 1, i, 1.0 / (1 + i));
  }
  t.add(n - 1, n - 1, 1.0);
  MultifrontalLdl ldl;
  ldl.analyse(t.n, t.row, t.col);
  ASSERT_EQ(ldl.factorize(t.value.data(), 1e-8), MultifrontalLdl::Status::Ok);
  const Eigen::MatrixXd A = t.dense();
  EXPECT_EQ(ldl.negativeEigenvalues(), negativeEigenvalues(A));
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0), x = b;
  ldl.solve(x.data());
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-12);
}

// Through Ipopt's MA27 interface: the standard problems reach the same optimum in the same
// iterations as with MUMPS (both solve the same KKT systems to working precision).
TEST(MultifrontalLdl, IpoptSolvesTheStandardProblemsWithIt)
{
  for (const char* name : {"brachistochrone", "goddard"})
  {
    StandardProblem sp;
    std::string error;
    ASSERT_TRUE(makeStandardProblem(name, 50, sp, error)) << error;
    SolverOptions options;
    options.hessian = HessianMode::Exact;
    options.linear_solver = "mumps";
    const OcpSolution mumps = solveOcp(sp.problem, options);
    options.linear_solver = "multifrontal";
    const long before = multifrontalLdlCounters().factorizations;
    const OcpSolution ours = solveOcp(sp.problem, options);
    ASSERT_EQ(ours.status, SolveStatus::Optimal) << name << ": " << ours.message;
    EXPECT_GE(multifrontalLdlCounters().factorizations - before, ours.iterations) << name;
    EXPECT_NEAR(ours.objective, mumps.objective, 1e-7 * std::max(1.0, std::fabs(mumps.objective))) << name;
    EXPECT_NEAR(ours.iterations, mumps.iterations, 2) << name;
  }
}

// MA27's routines as Ipopt calls them, on [[4, 1], [1, -3]] (lower triangle, 1-based): MA27BD
// reports one negative eigenvalue and MA27CD solves A x = (5, -2) to x = (1, 1). Once the
// factorization is released (or IW never held its handle), MA27CD throws and leaves the reason for
// solveOcp instead of returning an unsolved right-hand side.
TEST(MultifrontalLdl, Ma27SolveWithoutItsFactorizationThrows)
{
  const Ma27Routines ma27 = multifrontalLdlMa27Routines();
  releaseMultifrontalLdlFactors();
  takeMultifrontalLdlFailure();
  int n = 2, nz = 3, liw = 10, la = 3, nsteps = 0, iflag = 0, maxfrt = 0;
  const int irn[] = {1, 2, 2}, icn[] = {1, 1, 2};
  double a[] = {4.0, 1.0, -3.0}, cntl[5], ops = 0.0, w[2];
  int icntl[30], info[20], iw[10] = {0}, ikeep[6] = {0}, iw1[4] = {0};
  ma27.ma27id(icntl, cntl);
  ma27.ma27ad(&n, &nz, irn, icn, iw, &liw, ikeep, iw1, &nsteps, &iflag, icntl, cntl, info, &ops);
  ASSERT_EQ(info[0], 0);
  ma27.ma27bd(&n, &nz, irn, icn, a, &la, iw, &liw, ikeep, &nsteps, &maxfrt, iw1, icntl, cntl, info);
  ASSERT_EQ(info[0], 0);
  EXPECT_EQ(info[14], 1) << "negative eigenvalues";
  double rhs[] = {5.0, -2.0};
  ma27.ma27cd(&n, a, &la, iw, &liw, w, &maxfrt, rhs, iw1, &nsteps, icntl, cntl);
  EXPECT_NEAR(rhs[0], 1.0, 1e-14);
  EXPECT_NEAR(rhs[1], 1.0, 1e-14);
  EXPECT_EQ(takeMultifrontalLdlFailure(), "");

  EXPECT_EQ(releaseMultifrontalLdlFactors(), 1);
  double unsolved[] = {5.0, -2.0};
  EXPECT_THROW(ma27.ma27cd(&n, a, &la, iw, &liw, w, &maxfrt, unsolved, iw1, &nsteps, icntl, cntl),
               MultifrontalLdlInterfaceError);
  const std::string released = takeMultifrontalLdlFailure();
  EXPECT_NE(released.find("MA27CD"), std::string::npos) << released;
  EXPECT_NE(released.find("not registered in this thread"), std::string::npos) << released;

  int blank[10] = {0};
  EXPECT_THROW(ma27.ma27cd(&n, a, &la, blank, &liw, w, &maxfrt, unsolved, iw1, &nsteps, icntl, cntl),
               MultifrontalLdlInterfaceError);
  const std::string no_handle = takeMultifrontalLdlFailure();
  EXPECT_NE(no_handle.find("no factorization handle"), std::string::npos) << no_handle;
}

// Solves in parallel threads (the node's planning threads) are independent: each thread keeps its
// own factorizations, so one finishing (and freeing its own) never touches another's. Every
// parallel solve reproduces the sequential objective and iteration count exactly.
TEST(MultifrontalLdl, ParallelSolvesMatchSequentialOnes)
{
  const std::vector<std::pair<std::string, int>> cases = {
      {"goddard", 50}, {"brachistochrone", 40}, {"bryson_denham", 30}, {"goddard", 30}};
  std::vector<StandardProblem> problems(cases.size());
  std::vector<OcpSolution> sequential(cases.size());
  SolverOptions options;
  options.hessian = HessianMode::Exact;
  options.linear_solver = "multifrontal";
  for (size_t i = 0; i < cases.size(); ++i)
  {
    std::string error;
    ASSERT_TRUE(makeStandardProblem(cases[i].first, cases[i].second, problems[i], error)) << error;
    sequential[i] = solveOcp(problems[i].problem, options);
    ASSERT_EQ(sequential[i].status, SolveStatus::Optimal) << cases[i].first;
  }
  constexpr int kRounds = 3;
  std::vector<std::vector<OcpSolution>> parallel(cases.size(), std::vector<OcpSolution>(kRounds));
  std::vector<std::thread> threads;
  for (size_t i = 0; i < cases.size(); ++i)
    threads.emplace_back([&, i] {
      for (int round = 0; round < kRounds; ++round)
        parallel[i][round] = solveOcp(problems[i].problem, options);
    });
  for (auto& t : threads)
    t.join();
  for (size_t i = 0; i < cases.size(); ++i)
    for (int round = 0; round < kRounds; ++round)
    {
      const OcpSolution& p = parallel[i][round];
      ASSERT_EQ(p.status, SolveStatus::Optimal) << cases[i].first << " round " << round << ": " << p.message;
      EXPECT_EQ(p.iterations, sequential[i].iterations) << cases[i].first;
      EXPECT_EQ(p.objective, sequential[i].objective) << cases[i].first;
    }
  EXPECT_EQ(releaseMultifrontalLdlFactors(), 0) << "a solve left factorizations behind in this thread";
}

// An unknown linear solver is a clear error, not an Ipopt exception.
TEST(MultifrontalLdl, UnknownLinearSolverIsReported)
{
  StandardProblem sp;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("double_integrator", 10, sp, error)) << error;
  SolverOptions options;
  options.linear_solver = "ma57";
  const OcpSolution sol = solveOcp(sp.problem, options);
  EXPECT_EQ(sol.status, SolveStatus::InvalidProblem);
  EXPECT_NE(sol.message.find("linear_solver"), std::string::npos) << sol.message;
}
}  // namespace
