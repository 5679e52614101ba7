#include "porthos/common/thread_priority.hpp"

#include <sys/resource.h>
#include <unistd.h>

namespace porthos {

bool prioritize_this_thread(ThreadRole role) {
  const int nice = role == ThreadRole::simulation ? -10 : -5;
  // PRIO_PROCESS with a thread id sets that one thread's nice value (Linux).
  return setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), nice) == 0;
}

}  // namespace porthos
