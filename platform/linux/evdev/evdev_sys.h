#pragma once
// The system calls the live-device layer makes, as one small interface, so the ioctl, read,
// hot-plug and ENODEV paths run against a fake kernel in tests (tests/unit/evdev/fake_evdev.h)
// and against the real one on a device (linuxEvdevSys()). Every call returns a negative errno on
// failure, never -1 with errno.
#include <time.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "platform/linux/evdev/evdev_types.h"

namespace folio::platform::evdev {

class EvdevSys {
 public:
  virtual ~EvdevSys() = default;
  // open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC): an fd or -errno.
  virtual int open(const std::string& path) = 0;
  virtual void close(int fd) = 0;
  // read(2): bytes read, or -errno (-EAGAIN when nothing is ready).
  virtual long read(int fd, void* buf, std::size_t len) = 0;
  // ioctl(2): >= 0, or -errno.
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  // The entries of a directory (names only), or -errno.
  virtual int listDir(const std::string& dir, std::vector<std::string>& names) = 0;
  // inotify_init1(IN_NONBLOCK | IN_CLOEXEC) and inotify_add_watch: an fd / watch or -errno.
  virtual int inotifyInit() = 0;
  virtual int inotifyAddWatch(int fd, const std::string& dir, std::uint32_t mask) = 0;
  // clock_gettime in microseconds.
  virtual std::int64_t nowUs(clockid_t clock) = 0;
  // poll(2) for POLLIN on one fd: 1 readable, 0 timed out, -errno (-EINTR: a signal).
  virtual int waitReadable(int fd, int timeout_ms) = 0;
};

EvdevSys& linuxEvdevSys();

// The ioctls on an open event device, through `sys`:
// EVIOCGNAME, EVIOCGID, EVIOCGPROP, EVIOCGBIT (all types) and EVIOCGABS (every axis).
int queryCaps(EvdevSys& sys, int fd, DeviceCaps& caps);
// EVIOCGKEY, EVIOCGABS (current values) and EVIOCGMTSLOTS for the kMtAxes the device has.
int queryState(EvdevSys& sys, int fd, const DeviceCaps& caps, DeviceState& state);
// Reads up to `max` struct input_event (24 bytes on 64-bit, 16 on 32-bit ARM) in one read(2):
// how many, 0 when none is ready (EAGAIN), or -errno (-ENODEV once the device is gone).
int readEvents(EvdevSys& sys, int fd, RawEvent* out, int max);

// folio-touch record: the evemu recording of the open device `fd` (its description, with the
// current axis values, then its events with times from the first one), handed to `write` in
// pieces, whole frames only, until stop() says so or the device fails. 0, or the -errno that
// ended it (-ENODEV: unplugged).
int recordDevice(EvdevSys& sys, int fd, const std::string& path, const std::function<bool()>& stop,
                 const std::function<void(const std::string&)>& write);

}  // namespace folio::platform::evdev
