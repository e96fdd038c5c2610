// The real V4L2 system calls behind the seam.
#include "drivers/camera/v4l2_io.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>

namespace rgbt::drivers {

int ioctl_retrying(V4l2Io& io, int fd, unsigned long request, void* argument) {
  int result = 0;
  do {
    result = io.ioctl(fd, request, argument);
  } while (result < 0 && errno == EINTR);
  return result;
}

int LinuxV4l2Io::open(const char* path, int flags) { return ::open(path, flags); }
int LinuxV4l2Io::close(int fd) { return ::close(fd); }
int LinuxV4l2Io::ioctl(int fd, unsigned long request, void* argument) {
  return ::ioctl(fd, request, argument);
}
void* LinuxV4l2Io::mmap(std::size_t length, int fd, off_t offset) {
  return ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, offset);
}
int LinuxV4l2Io::munmap(void* address, std::size_t length) { return ::munmap(address, length); }
int LinuxV4l2Io::poll(int fd, int timeout_ms) {
  pollfd request{fd, POLLIN, 0};
  const int ready = ::poll(&request, 1, timeout_ms);
  // A device that went away reports POLLERR: the caller's DQBUF then sees ENODEV.
  return ready;
}

}  // namespace rgbt::drivers
