/// \file ipopt_linear_solver.h
/// \brief MultifrontalLdl as Ipopt's linear solver.
///
/// Ipopt 3.11 as Debian builds it has MUMPS compiled in and a linear-solver loader for HSL's
/// MA27, whose four routines an application may hand over itself (LSL_setMA27). This library
/// hands over MultifrontalLdl behind MA27's calling convention (MA27AD analysis, MA27BD
/// factorization with the inertia in INFO(15), MA27CD solve), so Ipopt's "ma27" option solves its
/// KKT systems with it, inertia correction and pivot-tolerance increases (ma27_pivtol,
/// ma27_pivtolmax) included. SolverOptions::linear_solver "multifrontal" selects it. Unlike MUMPS
/// (global state, one solve per process at a time) it lets solves run in parallel threads: Ipopt
/// 3.11 keeps its only shared counter (TaggedObject's tag) thread-local.
///
/// MA27's calling convention has no place for a handle, so MA27AD writes one (a tag, the index in
/// the calling thread's registry of factorizations and a serial number) into the IKEEP array
/// Ipopt keeps for it, and MA27BD copies it into IW for MA27CD. A routine that finds no valid
/// handle there (the factorization was released, or belongs to another thread) throws
/// MultifrontalLdlInterfaceError: Ipopt ends the solve (NonIpopt_Exception_Thrown) and solveOcp
/// reports status Failed with this interface's message. The signatures are those of Ipopt 3.11's
/// HSL loader (LSL_setMA27); CMakeLists.txt refuses to configure with another
/// Ipopt version.
#pragma once

#include <stdexcept>
#include <string>

namespace uam_trajopt
{
/// Hand MultifrontalLdl to Ipopt as MA27 (idempotent, thread-safe).
void registerMultifrontalLdlWithIpopt();

/// Why an MA27 routine of this interface stopped a solve (see file doc).
class MultifrontalLdlInterfaceError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The message of the last MultifrontalLdlInterfaceError in this thread, cleared by this call;
/// empty if there was none since the last call.
std::string takeMultifrontalLdlFailure();

/// The four MA27 routines handed to Ipopt (MA27's Fortran calling convention: every argument by
/// pointer, 1-based indices), for tests that drive the interface without Ipopt.
struct Ma27Routines
{
  void (*ma27ad)(int* N, int* NZ, const int* IRN, const int* ICN, int* IW, int* LIW, int* IKEEP, int* IW1,
                 int* NSTEPS, int* IFLAG, int* ICNTL, double* CNTL, int* INFO, double* OPS);
  void (*ma27bd)(int* N, int* NZ, const int* IRN, const int* ICN, double* A, int* LA, int* IW, int* LIW,
                 int* IKEEP, int* NSTEPS, int* MAXFRT, int* IW1, int* ICNTL, double* CNTL, int* INFO);
  void (*ma27cd)(int* N, double* A, int* LA, int* IW, int* LIW, double* W, int* MAXFRT, double* RHS, int* IW1,
                 int* NSTEPS, int* ICNTL, double* CNTL);
  void (*ma27id)(int* ICNTL, double* CNTL);
};
Ma27Routines multifrontalLdlMa27Routines();

/// Free the factorizations Ipopt left behind in this thread (call once its application is
/// destroyed: Ipopt frees only its own MA27 work arrays). Each thread keeps its own, so solves in
/// several threads at once are independent. Returns how many were freed.
int releaseMultifrontalLdlFactors();

/// Counters over the process, for tests and benchmarks.
struct MultifrontalLdlCounters
{
  long analyses = 0;
  long factorizations = 0;
  long solves = 0;
  long delayed_pivots = 0;
  int largest_front = 0;
};
MultifrontalLdlCounters multifrontalLdlCounters();
}  // namespace uam_trajopt
