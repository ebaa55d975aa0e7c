#pragma once
// A fake kernel behind EvdevSys: event devices with their state (what EVIOCGKEY, EVIOCGABS and
// EVIOCGMTSLOTS report), one client buffer each (what read(2) returns as struct input_event),
// SYN_DROPPED on overflow, unplug/replug and revoke (ENODEV), EVIOCSCLOCKID, and an inotify fd
// on the directory. The ioctl requests are decoded from their numbers as the kernel does, so the
// real queryCaps/queryState/readEvents code runs against it, with this platform's input_event
// layout (24 bytes on 64-bit, 16 on 32-bit ARM).
#include <linux/input.h>
#include <sys/inotify.h>
#include <sys/ioctl.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "platform/linux/evdev/evdev_sys.h"

namespace folio::test {

using platform::evdev::DeviceCaps;
using platform::evdev::DeviceState;
using platform::evdev::kMaxDeviceSlots;
using platform::evdev::kMtAxes;
using platform::evdev::kMtAxisCount;

struct FakeDevice {
  std::string path;
  DeviceCaps caps;
  DeviceState state;
  std::deque<input_event> queue;  // the open client's buffer
  std::size_t capacity = 1024;    // events; one more gives SYN_DROPPED (as evdev does)
  bool present = true;            // the node exists
  bool dead = false;              // the open fd reads ENODEV (unplugged or revoked)
  int open_errno = 0;             // e.g. EACCES until "udev" fixes the permissions
  bool refuse_clock = false;      // EVIOCSCLOCKID fails with EINVAL
  int clock = CLOCK_REALTIME;     // the client's clock (evdev's default is CLOCK_REALTIME)
  int fd = -1;
  int opens = 0;
  int cur_slot = 0;  // for emit(): the kernel's current slot

  int slots() const { return std::min(caps.abs[ABS_MT_SLOT].maximum + 1, kMaxDeviceSlots); }

  // The kernel state changes as an event passes, whether or not the client gets it.
  void apply(unsigned type, unsigned code, int value) {
    if (type == EV_KEY && code < KEY_CNT) state.keys[code] = value != 0;
    if (type != EV_ABS || code >= ABS_CNT) return;
    state.abs[code] = value;
    if (code == ABS_MT_SLOT) {
      cur_slot = value;
      return;
    }
    for (int a = 0; a < kMtAxisCount; ++a)
      if (kMtAxes[a] == code && cur_slot >= 0 && cur_slot < kMaxDeviceSlots)
        state.slots[static_cast<std::size_t>(a)][static_cast<std::size_t>(cur_slot)] = value;
  }
};

class FakeEvdev final : public platform::evdev::EvdevSys {
 public:
  std::int64_t mono_us = 5'000'000'000;        // CLOCK_MONOTONIC now
  std::int64_t real_offset_us = 1'700'000'000'000'000;  // CLOCK_REALTIME = mono + this
  std::vector<std::shared_ptr<FakeDevice>> devices;
  std::vector<std::string> other_entries = {"by-id", "by-path", "mice", "mouse0"};
  bool inotify_ok = true;
  std::vector<std::string> log;  // ioctls and opens, for tests that check the calls

  std::shared_ptr<FakeDevice> add(const std::string& path, const DeviceCaps& caps) {
    auto d = std::make_shared<FakeDevice>();
    d->path = path;
    d->caps = caps;
    d->state.slots[0].fill(-1);
    devices.push_back(d);
    return d;
  }

  // The kernel emits one event to the device (timestamped now with the client's clock).
  void emit(FakeDevice& d, unsigned type, unsigned code, int value) {
    d.apply(type, code, value);
    if (d.fd < 0) return;
    if (d.queue.size() >= d.capacity) {  // evdev: drop all, queue SYN_DROPPED, then this event
      d.queue.clear();
      d.queue.push_back(make(d, EV_SYN, SYN_DROPPED, 0));
    }
    d.queue.push_back(make(d, type, code, value));
  }
  // An event the client never sees (lost in an overflow): only the state changes.
  void lose(FakeDevice& d, unsigned type, unsigned code, int value) { d.apply(type, code, value); }
  // The client's buffer overflowed: everything queued is gone, SYN_DROPPED is next.
  void overflow(FakeDevice& d) {
    d.queue.clear();
    d.queue.push_back(make(d, EV_SYN, SYN_DROPPED, 0));
  }
  // Queue a raw event as given (its time included), without touching the state.
  void queueRaw(FakeDevice& d, const input_event& e) { d.queue.push_back(e); }

  void unplug(FakeDevice& d) {
    d.dead = true;
    d.present = false;
    notify(d, IN_DELETE);
  }
  void revoke(FakeDevice& d) { d.dead = true; }
  void replug(FakeDevice& d, std::uint32_t mask = IN_CREATE) {
    d.present = true;
    notify(d, mask);
  }
  void notify(const FakeDevice& d, std::uint32_t mask) {
    const std::string name = d.path.substr(d.path.rfind('/') + 1);
    const std::size_t len = (name.size() + 1 + 3) / 4 * 4;
    inotify_event ev{};
    ev.wd = 1;
    ev.mask = mask;
    ev.len = static_cast<std::uint32_t>(len);
    const std::size_t at = inotify_bytes.size();
    inotify_bytes.resize(at + sizeof ev + len, 0);
    std::memcpy(inotify_bytes.data() + at, &ev, sizeof ev);
    std::memcpy(inotify_bytes.data() + at + sizeof ev, name.data(), name.size());
  }

  // EvdevSys
  int open(const std::string& path) override {
    log.push_back("open " + path);
    for (auto& d : devices) {
      if (d->path != path || !d->present) continue;
      if (d->open_errno) return -d->open_errno;
      d->fd = next_fd_++;
      d->dead = false;
      d->queue.clear();
      d->clock = CLOCK_REALTIME;
      ++d->opens;
      return d->fd;
    }
    return -ENOENT;
  }
  void close(int fd) override {
    if (fd == kInotifyFd) {
      inotify_open = false;
      return;
    }
    if (FakeDevice* d = byFd(fd)) {
      d->fd = -1;
      d->queue.clear();
    }
    ++closes;
  }
  long read(int fd, void* buf, std::size_t len) override {
    if (fd == kInotifyFd) {
      if (inotify_bytes.empty()) return -EAGAIN;
      const std::size_t n = std::min(len, inotify_bytes.size());
      std::memcpy(buf, inotify_bytes.data(), n);
      inotify_bytes.erase(inotify_bytes.begin(), inotify_bytes.begin() + static_cast<long>(n));
      return static_cast<long>(n);
    }
    FakeDevice* d = byFd(fd);
    if (!d) return -EBADF;
    if (d->dead) return -ENODEV;
    if (d->queue.empty()) return -EAGAIN;
    const std::size_t want = len / sizeof(input_event);
    if (want == 0) return -EINVAL;
    std::size_t n = 0;
    auto* out = static_cast<input_event*>(buf);
    while (n < want && !d->queue.empty()) {
      out[n++] = d->queue.front();
      d->queue.pop_front();
    }
    reads++;
    return static_cast<long>(n * sizeof(input_event));
  }
  int ioctl(int fd, unsigned long request, void* arg) override {
    FakeDevice* d = byFd(fd);
    if (!d) return -EBADF;
    if (d->dead) return -ENODEV;
    if (_IOC_TYPE(request) != 'E') return -ENOTTY;
    const unsigned nr = _IOC_NR(request), size = _IOC_SIZE(request);
    if (request == EVIOCSCLOCKID) {
      log.push_back("EVIOCSCLOCKID");
      if (d->refuse_clock) return -EINVAL;
      d->clock = *static_cast<int*>(arg);
      return 0;
    }
    if (request == EVIOCGID) {
      input_id id{};
      id.bustype = d->caps.bustype;
      id.vendor = d->caps.vendor;
      id.product = d->caps.product;
      id.version = d->caps.version;
      std::memcpy(arg, &id, sizeof id);
      return 0;
    }
    if (nr == 0x06) {  // EVIOCGNAME(len)
      const std::size_t n = std::min<std::size_t>(size, d->caps.name.size() + 1);
      std::memcpy(arg, d->caps.name.c_str(), n);
      return static_cast<int>(n);
    }
    if (nr == 0x09) return bits(arg, size, [&](int b) { return b < INPUT_PROP_CNT && d->caps.props.test(b); });
    if (nr == 0x18) {  // EVIOCGKEY(len)
      log.push_back("EVIOCGKEY");
      return bits(arg, size, [&](int b) { return b < KEY_CNT && d->state.keys.test(b); });
    }
    if (nr == 0x0a) {  // EVIOCGMTSLOTS(len)
      auto* v = static_cast<std::int32_t*>(arg);
      const unsigned code = static_cast<unsigned>(v[0]);
      log.push_back("EVIOCGMTSLOTS " + std::to_string(code));
      if (!d->caps.has(EV_ABS, ABS_MT_SLOT)) return -EINVAL;
      int a = -1;
      for (int i = 0; i < kMtAxisCount; ++i)
        if (kMtAxes[i] == code) a = i;
      if (a < 0) return -EINVAL;
      const int max = static_cast<int>((size - 4) / 4);
      for (int s = 0; s < d->slots() && s < max; ++s)
        v[1 + s] = d->state.slots[static_cast<std::size_t>(a)][static_cast<std::size_t>(s)];
      return 0;
    }
    if (nr >= 0x20 && nr < 0x20 + EV_CNT) {  // EVIOCGBIT(type, len)
      const unsigned type = nr - 0x20;
      if (type == 0) return bits(arg, size, [&](int b) { return b < EV_CNT && (b == EV_SYN || d->caps.hasType(b)); });
      return bits(arg, size, [&](int b) { return d->caps.has(type, static_cast<unsigned>(b)); });
    }
    if (nr >= 0x40 && nr < 0x40 + ABS_CNT && (_IOC_DIR(request) & _IOC_READ)) {  // EVIOCGABS(abs)
      const unsigned code = nr - 0x40;
      if (!d->caps.has(EV_ABS, code)) return -EINVAL;
      log.push_back("EVIOCGABS " + std::to_string(code));
      input_absinfo a{};
      a.value = d->state.abs[code];
      a.minimum = d->caps.abs[code].minimum;
      a.maximum = d->caps.abs[code].maximum;
      a.fuzz = d->caps.abs[code].fuzz;
      a.flat = d->caps.abs[code].flat;
      a.resolution = d->caps.abs[code].resolution;
      std::memcpy(arg, &a, sizeof a);
      return 0;
    }
    return -EINVAL;
  }
  int listDir(const std::string& dir, std::vector<std::string>& names) override {
    for (const std::string& n : other_entries) names.push_back(n);
    for (auto& d : devices) {
      const std::size_t slash = d->path.rfind('/');
      if (d->present && d->path.substr(0, slash) == dir) names.push_back(d->path.substr(slash + 1));
    }
    return 0;
  }
  int inotifyInit() override {
    if (!inotify_ok) return -EMFILE;
    inotify_open = true;
    return kInotifyFd;
  }
  int inotifyAddWatch(int, const std::string& dir, std::uint32_t) override {
    watched = dir;
    return 1;
  }
  int waitReadable(int fd, int) override {  // never blocks: 0 means "nothing yet"
    if (fd == kInotifyFd) return inotify_bytes.empty() ? 0 : 1;
    FakeDevice* d = byFd(fd);
    if (!d) return -EBADF;
    return d->dead || !d->queue.empty() ? 1 : 0;
  }
  std::int64_t nowUs(clockid_t clock) override {
    return clock == CLOCK_REALTIME ? mono_us + real_offset_us : mono_us;
  }

  static constexpr int kInotifyFd = 3;
  bool inotify_open = false;
  std::string watched;
  std::vector<char> inotify_bytes;
  int closes = 0;
  int reads = 0;

 private:
  input_event make(const FakeDevice& d, unsigned type, unsigned code, int value) const {
    input_event e{};
    const std::int64_t t = d.clock == CLOCK_MONOTONIC ? mono_us : mono_us + real_offset_us;
    e.input_event_sec = static_cast<decltype(e.input_event_sec)>(t / 1'000'000);
    e.input_event_usec = static_cast<decltype(e.input_event_usec)>(t % 1'000'000);
    e.type = static_cast<std::uint16_t>(type);
    e.code = static_cast<std::uint16_t>(code);
    e.value = value;
    return e;
  }
  FakeDevice* byFd(int fd) {
    for (auto& d : devices)
      if (d->fd == fd && fd >= 0) return d.get();
    return nullptr;
  }
  template <class Bit>
  static int bits(void* arg, unsigned size, Bit bit) {
    constexpr int kLong = static_cast<int>(sizeof(unsigned long) * CHAR_BIT);
    auto* out = static_cast<unsigned long*>(arg);
    const int longs = static_cast<int>(size / sizeof(unsigned long));
    std::fill(out, out + longs, 0ul);
    for (int b = 0; b < longs * kLong; ++b)
      if (bit(b)) out[b / kLong] |= 1ul << (b % kLong);
    return static_cast<int>(size);
  }
  int next_fd_ = 10;
};

}  // namespace folio::test
