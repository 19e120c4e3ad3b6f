// MultifrontalLdl behind Ipopt 3.11's MA27 interface (see ipopt_linear_solver.h).
#include <uam_trajopt/ipopt_linear_solver.h>
#include <uam_trajopt/multifrontal_ldl.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <string>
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

constexpr int kTag = 0x4d464c44;  // first handle word of IKEEP / IW: written here
constexpr int kHandleWords = 3;   // tag, registry index, serial number

// Ipopt calls MA27 from the thread that runs the solve, so each thread keeps its own
// factorizations: solves in different threads never see (or free) each other's.
struct Registered
{
  std::unique_ptr<MultifrontalLdl> solver;
  int serial;
};
thread_local std::vector<Registered> t_solvers;
thread_local int t_next_serial = 1;
thread_local std::string t_failure;  // why the shim stopped this thread's solve; empty if it did not
std::mutex g_counters_mutex;
uam_trajopt::MultifrontalLdlCounters g_counters;

/// Ends the solve: Ipopt reports NonIpopt_Exception_Thrown, solveOcp the message.
[[noreturn]] void fail(const char* routine, const std::string& why)
{
  t_failure = std::string("MultifrontalLdl MA27 interface: ") + routine + ": " + why;
  throw uam_trajopt::MultifrontalLdlInterfaceError(t_failure);
}

/// The factorization whose handle Ipopt passed back in `words` (IKEEP or IW); fails loudly when the
/// handle is not one this thread's registry holds (Ipopt's arrays were not written here, or the
/// factorization was released or belongs to another thread).
MultifrontalLdl& solverOf(const char* routine, const int* words, int length)
{
  if (length < kHandleWords || words[0] != kTag)
    fail(routine, "no factorization handle in Ipopt's work array (not analysed by this interface)");
  const int index = words[1], serial = words[2];
  if (index < 0 || static_cast<size_t>(index) >= t_solvers.size() || t_solvers[index].serial != serial)
    fail(routine, "factorization " + std::to_string(serial) + " is not registered in this thread (released, "
                  "or analysed in another thread): the solve cannot continue");
  return *t_solvers[index].solver;
}

void writeHandle(int* words, int index)
{
  words[0] = kTag;
  words[1] = index;
  words[2] = t_solvers[index].serial;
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
  t_solvers.push_back({std::move(solver), t_next_serial++});
  writeHandle(IKEEP, static_cast<int>(t_solvers.size()) - 1);
  std::lock_guard<std::mutex> lock(g_counters_mutex);
  ++g_counters.analyses;
  *NSTEPS = 1;
  INFO[4] = std::max(1, nz);    // "real workspace": Ipopt's values array only
  INFO[5] = kHandleWords;       // "integer workspace": the handle of this factorization
  *OPS = 0.0;
}

void ma27bd(int* N, int*, const int*, const int*, double* A, int*, int* IW, int* LIW, int* IKEEP, int*,
            int* MAXFRT, int*, int*, double* CNTL, int* INFO)
{
  std::fill(INFO, INFO + 20, 0);
  MultifrontalLdl& solver = solverOf("MA27BD", IKEEP, 3 * *N);  // IKEEP: 3 N words
  if (*LIW < kHandleWords)
    fail("MA27BD", "IW (" + std::to_string(*LIW) + " words) cannot hold the factorization handle");
  const MultifrontalLdl::Status status = solver.factorize(A, CNTL[0]);
  std::copy(IKEEP, IKEEP + kHandleWords, IW);
  *MAXFRT = std::max(1, solver.largestFront());
  INFO[14] = solver.negativeEigenvalues();
  if (status == MultifrontalLdl::Status::Singular)
  {
    INFO[0] = 3;  // rank deficient: Ipopt perturbs the KKT system and factorizes again
    INFO[1] = solver.rank();
  }
  std::lock_guard<std::mutex> lock(g_counters_mutex);
  ++g_counters.factorizations;
  g_counters.delayed_pivots += solver.delayedPivots();
  g_counters.largest_front = std::max(g_counters.largest_front, solver.largestFront());
}

void ma27cd(int*, double*, int*, int* IW, int* LIW, double*, int*, double* RHS, int*, int*, int*, double*)
{
  solverOf("MA27CD", IW, *LIW).solve(RHS);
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

Ma27Routines multifrontalLdlMa27Routines() { return {&ma27ad, &ma27bd, &ma27cd, &ma27id}; }

std::string takeMultifrontalLdlFailure()
{
  std::string failure;
  failure.swap(t_failure);
  return failure;
}

MultifrontalLdlCounters multifrontalLdlCounters()
{
  std::lock_guard<std::mutex> lock(g_counters_mutex);
  return g_counters;
}
}  // namespace uam_trajopt
