// The real system calls behind EvdevSys: a line each.
#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/inotify.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>

#include "platform/linux/evdev/evdev_sys.h"

namespace folio::platform::evdev {
namespace {

class LinuxEvdevSys final : public EvdevSys {
 public:
  int open(const std::string& path) override {
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    return fd >= 0 ? fd : -errno;
  }
  void close(int fd) override { ::close(fd); }
  long read(int fd, void* buf, std::size_t len) override {
    for (;;) {
      const ssize_t n = ::read(fd, buf, len);
      if (n >= 0) return static_cast<long>(n);
      if (errno != EINTR) return -errno;
    }
  }
  int ioctl(int fd, unsigned long request, void* arg) override {
    const int r = ::ioctl(fd, request, arg);
    return r >= 0 ? r : -errno;
  }
  int listDir(const std::string& dir, std::vector<std::string>& names) override {
    DIR* d = ::opendir(dir.c_str());
    if (!d) return -errno;
    while (const dirent* e = ::readdir(d)) names.emplace_back(e->d_name);
    ::closedir(d);
    return 0;
  }
  int inotifyInit() override {
    const int fd = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    return fd >= 0 ? fd : -errno;
  }
  int inotifyAddWatch(int fd, const std::string& dir, std::uint32_t mask) override {
    const int w = ::inotify_add_watch(fd, dir.c_str(), mask);
    return w >= 0 ? w : -errno;
  }
  std::int64_t nowUs(clockid_t clock) override {
    timespec ts{};
    ::clock_gettime(clock, &ts);
    return std::int64_t(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
  }
  int waitReadable(int fd, int timeout_ms) override {
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, timeout_ms);
    return r >= 0 ? r : -errno;
  }
};

}  // namespace

EvdevSys& linuxEvdevSys() {
  static LinuxEvdevSys sys;
  return sys;
}

}  // namespace folio::platform::evdev
