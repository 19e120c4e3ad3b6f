// MUMPS's save-size bookkeeping skipped inside a solve (see solve_clock.h for why).
#include <uam_trajopt/solve_clock.h>

#include <dlfcn.h>

#include <cstdint>

namespace
{
thread_local long t_skipped = 0;
using ComputeMemorySave = void (*)(void*, std::int64_t*, std::int64_t*);
}  // namespace

/// MUMPS 5.5 (module dmumps_save_restore): bytes a JOB=7 save of instance `id` would write.
/// Called after every analysis, factorization and solve, it walks the instance's 186 fields by
/// name (a Fortran SELECT CASE on strings): half of a small problem's solve in perf. Its results
/// only fill the informational INFO/RINFO entries of that size; Ipopt never saves an instance.
extern "C" void __dmumps_save_restore_MOD_dmumps_compute_memory_save(void* id, std::int64_t* file_size,
                                                                      std::int64_t* structure_size)
{
  if (uam_trajopt::insideSolve())
  {
    *file_size = 0;
    *structure_size = 0;
    ++t_skipped;
    return;
  }
  static const ComputeMemorySave mumps = reinterpret_cast<ComputeMemorySave>(
      dlsym(RTLD_NEXT, "__dmumps_save_restore_MOD_dmumps_compute_memory_save"));
  if (mumps)
    mumps(id, file_size, structure_size);
  else
    *file_size = *structure_size = 0;
}

namespace uam_trajopt
{
long mumpsSaveSizeSkips() { return t_skipped; }
}  // namespace uam_trajopt
