// getrusage for Ipopt's task timers inside a solve (see solve_clock.h for why).
#include <uam_trajopt/solve_clock.h>

#include <dlfcn.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <cstring>

namespace
{
thread_local bool t_in_solve = false;
thread_local struct timespec t_solve_start;
thread_local long t_readings = 0;

struct timespec monotonicNow()
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts;
}
}  // namespace

extern "C" int getrusage(__rusage_who_t who, struct rusage* usage) noexcept
{
  if (!t_in_solve || who != RUSAGE_SELF || usage == nullptr)
    return static_cast<int>(syscall(SYS_getrusage, who, usage));
  const struct timespec now = monotonicNow();
  long sec = now.tv_sec - t_solve_start.tv_sec, nsec = now.tv_nsec - t_solve_start.tv_nsec;
  if (nsec < 0)
  {
    --sec;
    nsec += 1000000000L;
  }
  std::memset(usage, 0, sizeof(*usage));
  usage->ru_utime.tv_sec = sec;
  usage->ru_utime.tv_usec = nsec / 1000;
  ++t_readings;
  return 0;
}

namespace uam_trajopt
{
SolveClockScope::SolveClockScope()
{
  t_solve_start = monotonicNow();
  t_in_solve = true;
}

SolveClockScope::~SolveClockScope() { t_in_solve = false; }

bool solveClockActive()
{
  using Getrusage = int (*)(__rusage_who_t, struct rusage*);
  const Getrusage resolved = reinterpret_cast<Getrusage>(dlsym(RTLD_DEFAULT, "getrusage"));
  return resolved == static_cast<Getrusage>(&::getrusage);
}

long solveClockReadings() { return t_readings; }

bool insideSolve() { return t_in_solve; }
}  // namespace uam_trajopt
