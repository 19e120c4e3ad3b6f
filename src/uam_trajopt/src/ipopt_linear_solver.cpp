// MultifrontalLdl behind Ipopt 3.11's MA27 interface (see ipopt_linear_solver.h).
#include <uam_trajopt/ipopt_linear_solver.h>
#include <uam_trajopt/multifrontal_ldl.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <vector>

extern "C"
{
  // Ipopt 3.11 HSLLoader: the application's MA27 routines (Fortran calling convention).
  typedef void (*ma27ad_t)(int* N, int* NZ, const int* IRN, const int* ICN, int* IW, int* LIW, int* IKEEP, int* IW1,
                           int* NSTEPS, int* IFLAG, int* ICNTL, double* CNTL, int* INFO, double* OPS);
  typedef void (*ma27bd_t)(int* N, int* NZ, const int* IRN, const int* ICN, double* A, int* LA, int* IW, int* LIW,
                           int* IKEEP, int* NSTEPS, int* MAXFRT, int* IW1, int* ICNTL, double* CNTL, int* INFO);
  typedef void (*ma27cd_t)(int* N, double* A, int* LA, int* IW, int* LIW, double* W, int* MAXFRT, double* RHS,
                           int* IW1, int* NSTEPS, int* ICNTL, double* CNTL);
  typedef void (*ma27id_t)(int* ICNTL, double* CNTL);
  void LSL_setMA27(ma27ad_t ma27ad, ma27bd_t ma27bd, ma27cd_t ma27cd, ma27id_t ma27id);
}

namespace
{
using uam_trajopt::MultifrontalLdl;

constexpr int kTag = 0x4d464c44;  // marks IKEEP / IW words written here

// Ipopt calls MA27 from the thread that runs the solve, so each thread keeps its own
// factorizations: solves in different threads never see (or free) each other's.
thread_local std::vector<std::unique_ptr<MultifrontalLdl>> t_solvers;
std::mutex g_counters_mutex;
uam_trajopt::MultifrontalLdlCounters g_counters;

MultifrontalLdl* solverOf(const int* words)
{
  if (words[0] != kTag || words[1] < 0)
    return nullptr;
  return static_cast<size_t>(words[1]) < t_solvers.size() ? t_solvers[words[1]].get() : nullptr;
}

void ma27id(int* icntl, double* cntl)
{
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
  cntl[0] = 0.1;  // MA27's default pivot threshold; Ipopt sets ma27_pivtol before each factorization
}

void ma27ad(int* N, int* NZ, const int* IRN, const int* ICN, int*, int*, int* IKEEP, int*, int* NSTEPS, int*, int*,
            double*, int* INFO, double* OPS)
{
  std::fill(INFO, INFO + 20, 0);
  const int n = *N, nz = *NZ;
  if (n < 1 || nz < 0)
  {
    INFO[0] = -1;  // nothing to analyse: Ipopt reports a linear-solver error instead of a crash
    return;
  }
  std::vector<int> row(nz), col(nz);
  for (int k = 0; k < nz; ++k)
  {
    row[k] = IRN[k] - 1;
    col[k] = ICN[k] - 1;
    if (row[k] < 0 || row[k] >= n || col[k] < 0 || col[k] >= n)
    {
      INFO[0] = 1;  // Ipopt: "The index a matrix is out of range"
      INFO[1] = k + 1;
      return;
    }
  }
  auto solver = std::make_unique<MultifrontalLdl>();
  solver->analyse(n, row, col);
  IKEEP[0] = kTag;
  IKEEP[1] = static_cast<int>(t_solvers.size());
  t_solvers.push_back(std::move(solver));
  std::lock_guard<std::mutex> lock(g_counters_mutex);
  ++g_counters.analyses;
  *NSTEPS = 1;
  INFO[4] = std::max(1, nz);  // "real workspace": Ipopt's values array only
  INFO[5] = 2;                // "integer workspace": the tag of this factorization
  *OPS = 0.0;
}

void ma27bd(int*, int*, const int*, const int*, double* A, int*, int* IW, int* LIW, int* IKEEP, int*, int* MAXFRT,
            int*, int*, double* CNTL, int* INFO)
{
  std::fill(INFO, INFO + 20, 0);
  MultifrontalLdl* solver = solverOf(IKEEP);
  if (!solver || *LIW < 2)
  {
    INFO[0] = -1;  // not analysed here: Ipopt reports a fatal linear-solver error
    return;
  }
  const MultifrontalLdl::Status status = solver->factorize(A, CNTL[0]);
  IW[0] = kTag;
  IW[1] = IKEEP[1];
  *MAXFRT = std::max(1, solver->largestFront());
  INFO[14] = solver->negativeEigenvalues();
  if (status == MultifrontalLdl::Status::Singular)
  {
    INFO[0] = 3;  // rank deficient: Ipopt perturbs the KKT system and factorizes again
    INFO[1] = solver->rank();
  }
  std::lock_guard<std::mutex> lock(g_counters_mutex);
  ++g_counters.factorizations;
  g_counters.delayed_pivots += solver->delayedPivots();
  g_counters.largest_front = std::max(g_counters.largest_front, solver->largestFront());
}

void ma27cd(int*, double*, int*, int* IW, int*, double*, int*, double* RHS, int*, int*, int*, double*)
{
  MultifrontalLdl* solver = solverOf(IW);
  if (!solver)
    return;
  solver->solve(RHS);
  std::lock_guard<std::mutex> lock(g_counters_mutex);
  ++g_counters.solves;
}
}  // namespace

namespace uam_trajopt
{
void registerMultifrontalLdlWithIpopt()
{
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&ma27ad, &ma27bd, &ma27cd, &ma27id); });
}

int releaseMultifrontalLdlFactors()
{
  const int n = static_cast<int>(t_solvers.size());
  t_solvers.clear();
  return n;
}

MultifrontalLdlCounters multifrontalLdlCounters()
{
  std::lock_guard<std::mutex> lock(g_counters_mutex);
  return g_counters;
}
}  // namespace uam_trajopt
