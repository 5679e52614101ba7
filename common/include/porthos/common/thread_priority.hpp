#pragma once
// Threads that keep time (the simulation loop, the renderer and the live OctoMap) get a larger
// share of contended cores than the HTTP threads (a lower nice is a larger scheduler weight),
// so polling clients slow the simulation and the map less. Linux gives each thread its own nice
// value; lowering it needs CAP_SYS_NICE (root) or an RLIMIT_NICE allowance (limits.conf).
// Without either, nothing changes.

namespace porthos {

enum class ThreadRole {
  simulation,  // nice -10: the real-time loop, a small share of a core
  perception,  // nice -5: rendering and OctoMap integration, bounded by their own rates
};

// Lowers the calling thread's nice value for `role` (or as far as RLIMIT_NICE allows, so the
// simulation is never below perception); false (and nothing changed) when the process may not
// lower it at all. Threads the calling thread starts later inherit its value.
bool prioritize_this_thread(ThreadRole role);

}  // namespace porthos
