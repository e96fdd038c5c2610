// The thin seam under the V4L2 backend: the system calls it makes, so a fake device can stand in.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>

namespace rgbt::drivers {

// Each call returns as the kernel's does: -1 with errno set on failure.
class V4l2Io {
 public:
  virtual ~V4l2Io() = default;
  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* argument) = 0;
  // PROT_READ | PROT_WRITE, MAP_SHARED; MAP_FAILED on failure.
  virtual void* mmap(std::size_t length, int fd, off_t offset) = 0;
  virtual int munmap(void* address, std::size_t length) = 0;
  // Waits for POLLIN on fd: > 0 ready, 0 timed out, -1 failed.
  virtual int poll(int fd, int timeout_ms) = 0;
};

// An ioctl retried while a signal interrupts it, as every V4L2 caller must.
int ioctl_retrying(V4l2Io& io, int fd, unsigned long request, void* argument);

// The real system calls.
class LinuxV4l2Io final : public V4l2Io {
 public:
  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* argument) override;
  void* mmap(std::size_t length, int fd, off_t offset) override;
  int munmap(void* address, std::size_t length) override;
  int poll(int fd, int timeout_ms) override;
};

}  // namespace rgbt::drivers
