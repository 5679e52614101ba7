#include "porthos/common/thread_priority.hpp"

#include <algorithm>

#include <sys/resource.h>
#include <unistd.h>

namespace porthos {

namespace {

// The lowest nice value an unprivileged process may set (RLIMIT_NICE allows 20 - its value).
int lowest_allowed_nice() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NICE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return 0;
  return 20 - static_cast<int>(std::min<rlim_t>(limit.rlim_cur, 40));
}

bool set_nice(int nice) {
  // PRIO_PROCESS with a thread id sets that one thread's nice value (Linux).
  return setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), nice) == 0;
}

}  // namespace

bool prioritize_this_thread(ThreadRole role) {
  const int wanted = role == ThreadRole::simulation ? -10 : -5;
  if (set_nice(wanted)) return true;  // CAP_SYS_NICE, or an allowance that reaches it
  // A smaller allowance: as low as it goes, so the simulation never ends up below perception.
  const int allowed = lowest_allowed_nice();
  return allowed < 0 && set_nice(std::max(wanted, allowed));
}

}  // namespace porthos
