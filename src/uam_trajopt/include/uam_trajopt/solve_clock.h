/// \file solve_clock.h
/// \brief Cheap process-time readings for Ipopt while a solve runs in the calling thread.
///
/// Ipopt 3.11 times every one of its tasks (TimedTask) with two getrusage(RUSAGE_SELF) calls per
/// start and per stop; the option to switch that off arrived only with Ipopt 3.14. On this
/// machine a system call is slow enough that those readings were 8-35 % of a solve (perf, EHang
/// CONOPs 0-4). This library defines getrusage: in a thread inside a SolveClockScope, it answers
/// RUSAGE_SELF from the monotonic clock (a vDSO read, no system call) as user time elapsed since
/// the scope began; everywhere else it is the kernel's getrusage. Ipopt's "CPU time", and with it
/// max_cpu_time, is therefore the wall time of the solve: a limit on how long the caller waits.
#pragma once

namespace uam_trajopt
{
/// While alive, getrusage(RUSAGE_SELF) in this thread reads the solve's wall time (see file doc).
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
}  // namespace uam_trajopt
