/// \file solve_clock.h
/// \brief Bookkeeping of the libraries under Ipopt made cheap while a solve runs in the calling
/// thread: process-time readings and MUMPS's save-size count.
///
/// Ipopt 3.11 times every one of its tasks (TimedTask) with two getrusage(RUSAGE_SELF) calls per
/// start and per stop; the option to switch that off arrived only with Ipopt 3.14. On this
/// machine a system call is slow enough that those readings were 8-35 % of a solve (perf, EHang
/// CONOPs 0-4). This library defines getrusage: in a thread inside a SolveClockScope, it answers
/// RUSAGE_SELF from the monotonic clock (a vDSO read, no system call) as user time elapsed since
/// the scope began; everywhere else it is the kernel's getrusage. Ipopt's "CPU time", and with it
/// max_cpu_time, is therefore the wall time of the solve: a limit on how long the caller waits.
///
/// MUMPS 5.5 computes, after every analysis, factorization and solve, how many bytes a save of
/// the instance (JOB=7) would take, by walking its fields by name: half of a small problem's solve
/// (perf: a 9-iteration double integrator, 7.3 -> 3.7 ms; EHang grid median -6 %). Ipopt never
/// saves; inside a SolveClockScope this library answers that size with 0 (mumps_save_size.cpp),
/// everywhere else MUMPS computes it.
#pragma once

namespace uam_trajopt
{
/// While alive, getrusage(RUSAGE_SELF) in this thread reads the solve's wall time and MUMPS skips
/// its save-size count (see file doc).
class SolveClockScope
{
public:
  SolveClockScope();
  ~SolveClockScope();
  SolveClockScope(const SolveClockScope&) = delete;
  SolveClockScope& operator=(const SolveClockScope&) = delete;
};

/// True when getrusage of this process resolves to this library's definition (it is linked before
/// libc), i.e. the cheap readings are in effect.
bool solveClockActive();

/// Number of getrusage calls answered from the solve clock by this thread so far (for tests).
long solveClockReadings();

/// True while a SolveClockScope is alive in this thread.
bool insideSolve();

/// Number of MUMPS save-size counts this thread skipped inside a solve so far (for tests).
long mumpsSaveSizeSkips();
}  // namespace uam_trajopt
