// SCHED_FIFO, mlockall, stack prefault, affinity and niceness for the calling thread.
#include "rt/rt_setup.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace rgbt::rt {
namespace {

// Touches the stack pages the thread will use, so the first deep call does not fault.
void prefault_stack(std::size_t bytes) {
  constexpr std::size_t chunk = 4096;
  for (std::size_t done = 0; done < bytes; done += chunk) {
    volatile unsigned char page[chunk];
    page[0] = 0;
    page[chunk - 1] = page[0];
  }
}

}  // namespace

std::vector<std::string> apply_rt(const RtRequest& request) {
  std::vector<std::string> warnings;
  if (request.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    warnings.push_back(std::string("mlockall refused: ") + std::strerror(errno) +
                       " (raise LimitMEMLOCK, or run with CAP_IPC_LOCK)");
  }
  if (request.prefault_stack_bytes > 0) prefault_stack(request.prefault_stack_bytes);
  if (request.fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = request.fifo_priority;
    if (const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); error != 0) {
      warnings.push_back("SCHED_FIFO priority " + std::to_string(request.fifo_priority) +
                         " refused: " + std::strerror(error) +
                         " (raise LimitRTPRIO, or run with CAP_SYS_NICE)");
    }
  }
  if (request.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(request.cpu), &set);
    if (const int error = pthread_setaffinity_np(pthread_self(), sizeof set, &set); error != 0) {
      warnings.push_back("CPU " + std::to_string(request.cpu) +
                         " refused: " + std::strerror(error));
    }
  }
  // Linux keeps a niceness per thread: PRIO_PROCESS with the thread's id sets this one's alone.
  if (request.nice > 0 && setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), request.nice) != 0)
    warnings.push_back("niceness " + std::to_string(request.nice) +
                       " refused: " + std::strerror(errno));
  return warnings;
}

}  // namespace rgbt::rt
