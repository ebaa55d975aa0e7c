// Live evdev devices: ioctls, batched reads, hot-plug, resync and ENODEV (see evdev_device.h).
#include "platform/linux/evdev/evdev_device.h"

#include <sys/inotify.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <climits>
#include <cstring>

#include "core/error.h"
#include "platform/linux/evdev/evemu.h"
#include "platform/linux/evdev/touch_decoder.h"

namespace folio::platform::evdev {
namespace {

using input::TouchEvent;
using input::TouchKind;

constexpr int kLongBits = static_cast<int>(sizeof(unsigned long) * CHAR_BIT);
constexpr int kBitLongs = (KEY_CNT + kLongBits - 1) / kLongBits;
constexpr int kBatch = 64;            // struct input_event per read(2)
constexpr int kMaxReadsPerPump = 32;  // per device and pump(), so one device cannot starve the rest
constexpr std::uint32_t kWatchMask = IN_CREATE | IN_ATTRIB | IN_MOVED_TO;

bool testBit(const unsigned long* bits, int n) {
  return (bits[n / kLongBits] >> (n % kLongBits)) & 1ul;
}

std::string errnoText(int negative_errno) { return std::strerror(-negative_errno); }

int eventNumber(const std::string& name) {
  if (name.size() <= 5 || name.compare(0, 5, "event") != 0) return -1;
  int n = 0;
  for (std::size_t i = 5; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || n > 100000) return -1;
    n = n * 10 + (name[i] - '0');
  }
  return n;
}

}  // namespace

int queryCaps(EvdevSys& sys, int fd, DeviceCaps& caps) {
  caps = DeviceCaps{};
  char name[256] = {};
  int r = sys.ioctl(fd, EVIOCGNAME(sizeof name - 1), name);
  if (r < 0) return r;  // not an evdev node
  caps.name = std::string(name, strnlen(name, sizeof name - 1));
  input_id id{};
  if (sys.ioctl(fd, EVIOCGID, &id) >= 0) {
    caps.bustype = id.bustype;
    caps.vendor = id.vendor;
    caps.product = id.product;
    caps.version = id.version;
  }
  unsigned long bits[kBitLongs] = {};
  if (sys.ioctl(fd, EVIOCGPROP(sizeof bits), bits) >= 0) {
    for (int p = 0; p < INPUT_PROP_CNT; ++p)
      if (testBit(bits, p)) caps.props.set(static_cast<std::size_t>(p));
  }
  unsigned long types[kBitLongs] = {};
  r = sys.ioctl(fd, EVIOCGBIT(0, sizeof types), types);
  if (r < 0) return r;
  for (unsigned type = 1; type < EV_CNT; ++type) {
    if (!testBit(types, static_cast<int>(type))) continue;
    std::fill(std::begin(bits), std::end(bits), 0ul);
    if (sys.ioctl(fd, EVIOCGBIT(type, sizeof bits), bits) < 0) continue;
    for (int code = 0; code < KEY_CNT; ++code)
      if (testBit(bits, code)) caps.set(type, static_cast<unsigned>(code));
  }
  for (unsigned code : {SYN_REPORT, SYN_CONFIG, SYN_DROPPED}) caps.set(EV_SYN, code);
  for (unsigned code = 0; code < ABS_CNT; ++code) {
    if (!caps.has(EV_ABS, code)) continue;
    input_absinfo a{};
    if (sys.ioctl(fd, EVIOCGABS(code), &a) < 0) continue;
    caps.abs[code] = {a.value, a.minimum, a.maximum, a.fuzz, a.flat, a.resolution};
  }
  return 0;
}

int queryState(EvdevSys& sys, int fd, const DeviceCaps& caps, DeviceState& state) {
  state = DeviceState{};
  if (caps.hasType(EV_KEY)) {
    unsigned long bits[kBitLongs] = {};
    const int r = sys.ioctl(fd, EVIOCGKEY(sizeof bits), bits);
    if (r < 0) return r;
    for (int code = 0; code < KEY_CNT; ++code)
      if (testBit(bits, code)) state.keys.set(static_cast<std::size_t>(code));
  }
  for (unsigned code = 0; code < ABS_CNT; ++code) {
    if (!caps.has(EV_ABS, code)) continue;
    input_absinfo a{};
    const int r = sys.ioctl(fd, EVIOCGABS(code), &a);
    if (r < 0) return r;
    state.abs[code] = a.value;
  }
  for (auto& axis : state.slots) axis.fill(0);
  state.slots[0].fill(-1);  // tracking ids: no contact
  if (!caps.has(EV_ABS, ABS_MT_SLOT)) return 0;
  for (int a = 0; a < kMtAxisCount; ++a) {
    if (!caps.has(EV_ABS, kMtAxes[a])) continue;
    std::int32_t buf[1 + kMaxDeviceSlots];
    buf[0] = kMtAxes[a];
    for (int i = 1; i <= kMaxDeviceSlots; ++i) buf[i] = a == 0 ? -1 : 0;
    const int r = sys.ioctl(fd, EVIOCGMTSLOTS(sizeof buf), buf);
    if (r < 0) return r;
    for (int i = 0; i < kMaxDeviceSlots; ++i)
      state.slots[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)] = buf[1 + i];
  }
  return 0;
}

int readEvents(EvdevSys& sys, int fd, RawEvent* out, int max) {
  input_event buf[kBatch];
  const int want = std::clamp(max, 0, kBatch);
  const long n = sys.read(fd, buf, sizeof(input_event) * static_cast<std::size_t>(want));
  if (n == -EAGAIN || n == -EWOULDBLOCK || n == 0) return 0;
  if (n < 0) return static_cast<int>(n);
  if (n % static_cast<long>(sizeof(input_event)) != 0) return -EINVAL;
  const int count = static_cast<int>(n / static_cast<long>(sizeof(input_event)));
  for (int i = 0; i < count; ++i) {
    out[i].t_us = std::int64_t(buf[i].input_event_sec) * 1'000'000 + std::int64_t(buf[i].input_event_usec);
    out[i].type = buf[i].type;
    out[i].code = buf[i].code;
    out[i].value = buf[i].value;
  }
  return count;
}

std::vector<std::string> listEventDevices(EvdevSys& sys, const std::string& dir) {
  std::vector<std::string> names;
  if (sys.listDir(dir, names) < 0) return {};
  std::vector<std::pair<int, std::string>> found;
  for (const std::string& n : names) {
    const int k = eventNumber(n);
    if (k >= 0) found.emplace_back(k, n);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> paths;
  for (const auto& [k, n] : found) paths.push_back(dir + "/" + n);
  return paths;
}

int recordDevice(EvdevSys& sys, int fd, const std::string& path, const std::function<bool()>& stop,
                 const std::function<void(const std::string&)>& write) {
  DeviceCaps caps;
  int r = queryCaps(sys, fd, caps);
  if (r < 0) return r;
  int clock = CLOCK_MONOTONIC;
  const bool monotonic = sys.ioctl(fd, EVIOCSCLOCKID, &clock) >= 0;
  DeviceState state;
  if (queryState(sys, fd, caps, state) >= 0)
    for (unsigned code = 0; code < ABS_CNT; ++code) caps.abs[code].value = state.abs[code];
  std::string head = evemuDescription(caps);
  head += "# Recorded by folio-touch record from " + path + (monotonic ? "" : " (clock: CLOCK_REALTIME)") + "\n";
  head += "################################\n#      Waiting for events      #\n################################\n";
  write(head);
  std::string frame;  // handed on whole at its SYN_REPORT: a recording never ends inside a frame
  bool started = false;
  std::int64_t t0 = 0;
  RawEvent batch[kBatch];
  while (!stop()) {
    const int w = sys.waitReadable(fd, -1);
    if (w == -EINTR) continue;  // a signal: stop() decides
    if (w < 0) return w;
    const int n = readEvents(sys, fd, batch, kBatch);
    if (n < 0) return n;
    for (int i = 0; i < n; ++i) {
      RawEvent e = batch[i];
      if (!started) {
        t0 = e.t_us;
        started = true;
      }
      e.t_us = e.t_us >= t0 ? e.t_us - t0 : 0;
      appendEvemuEvent(frame, e);
      if (e.type == EV_SYN && e.code == SYN_REPORT) {
        write(frame);
        frame.clear();
      }
    }
  }
  return 0;
}

namespace {

class EvdevTouchSource final : public DeviceTouchSource {
 public:
  EvdevTouchSource(EvdevSys& sys, const std::string& touch_path, const PanelTransform& transform, Warn warn,
                   const std::string& dir)
      : sys_(sys), only_path_(touch_path), transform_(transform), warn_(std::move(warn)) {
    if (!only_path_.empty()) {
      const std::size_t slash = only_path_.rfind('/');
      watch_dir_ = slash == std::string::npos ? "." : slash == 0 ? "/" : only_path_.substr(0, slash);
      only_name_ = slash == std::string::npos ? only_path_ : only_path_.substr(slash + 1);
    } else {
      watch_dir_ = dir;
    }
  }

  ~EvdevTouchSource() override {
    for (auto& d : devices_)
      if (d->fd >= 0) sys_.close(d->fd);
    if (inotify_fd_ >= 0) sys_.close(inotify_fd_);
  }

  void start() {
    const int in = sys_.inotifyInit();
    const int watch = in < 0 ? in : sys_.inotifyAddWatch(in, watch_dir_, kWatchMask);
    if (watch >= 0) {
      inotify_fd_ = in;
    } else {
      if (in >= 0) sys_.close(in);
      warn(watch_dir_ + ": no inotify watch (" + errnoText(watch) +
           "); devices that appear later or come back are not seen");
    }
    if (!only_path_.empty()) {
      std::string why;
      if (tryOpen(only_path_, true, &why) < 0) throw InputError(only_path_, 0, why);
      return;
    }
    for (const std::string& path : listEventDevices(sys_, watch_dir_)) tryOpen(path, false, nullptr);
    if (openCount() == 0)
      warn(watch_dir_ + ": no touch device or page keys found yet; waiting for one to appear");
  }

  int read(double now_ms, TouchEvent* out, int max) override {
    int n = 0;
    while (n < max && count_ > 0 && queue_[head_].t_ms <= now_ms) {
      out[n++] = queue_[head_];
      head_ = (head_ + 1) % queue_.size();
      --count_;
    }
    return n;
  }

  int pollFds(int* fds, int max) const override {
    int n = 0;
    if (inotify_fd_ >= 0 && n < max) fds[n++] = inotify_fd_;
    for (const auto& d : devices_)
      if (d->fd >= 0 && n < max) fds[n++] = d->fd;
    return n;
  }

  void pump() override {
    if (inotify_fd_ >= 0) readInotify();
    for (auto& d : devices_)
      if (d->fd >= 0) pumpDevice(*d);
  }

 private:
  struct Device {
    std::string path;
    int id = 0;
    int fd = -1;
    DeviceCaps caps;
    std::unique_ptr<TouchDecoder> decoder;
    bool realtime = false;  // EVIOCSCLOCKID refused: stamps are CLOCK_REALTIME
    bool gone = false;      // lost (ENODEV): waiting for inotify to bring it back
    bool warned_clock = false;
  };
  struct Owner {
    int device = -1;
    int slot = -1;
  };

  void warn(const std::string& line) {
    if (warn_) warn_(line);
  }

  int openCount() const {
    int n = 0;
    for (const auto& d : devices_) n += d->fd >= 0;
    return n;
  }

  Device* findDevice(const std::string& path) {
    for (auto& d : devices_)
      if (d->path == path) return d.get();
    return nullptr;
  }

  // Opens `path` if it is a touch or page-key device; < 0 (and `why`) if not.
  int tryOpen(const std::string& path, bool explicit_path, std::string* why) {
    Device* existing = findDevice(path);
    if (existing && existing->fd >= 0) return 0;
    const int fd = sys_.open(path);
    if (fd < 0) {
      if (why) *why = "cannot open: " + errnoText(fd);
      return fd;
    }
    DeviceCaps caps;
    int r = queryCaps(sys_, fd, caps);
    if (r < 0) {
      sys_.close(fd);
      if (why) *why = "not an evdev device (EVIOCGNAME/EVIOCGBIT: " + errnoText(r) + ")";
      return r;
    }
    const Protocol protocol = protocolOf(caps);
    if ((protocol == Protocol::None && !hasPageKeys(caps)) || (!explicit_path && isIndirectOrSensor(caps))) {
      sys_.close(fd);
      if (why) *why = "not a touch device: \"" + caps.name + "\" has no touch axes and no page keys";
      return -ENOTTY;
    }
    Device* d = existing;
    if (!d) {
      devices_.push_back(std::make_unique<Device>());
      d = devices_.back().get();
      d->path = path;
      d->id = next_id_++;
    }
    d->fd = fd;
    d->gone = false;
    d->caps = caps;
    d->decoder = std::make_unique<TouchDecoder>(caps, transform_);
    int clock = CLOCK_MONOTONIC;
    r = sys_.ioctl(fd, EVIOCSCLOCKID, &clock);
    d->realtime = r < 0;
    if (d->realtime && !d->warned_clock) {
      warn(path + ": EVIOCSCLOCKID(CLOCK_MONOTONIC) refused (" + errnoText(r) +
           "); its CLOCK_REALTIME timestamps are converted");
      d->warned_clock = true;
    }
    resync(*d);  // contacts already down are Downs; the decoder starts in the current slot
    return 0;
  }

  void readInotify() {
    alignas(inotify_event) char buf[4096];
    for (int round = 0; round < 16; ++round) {
      const long n = sys_.read(inotify_fd_, buf, sizeof buf);
      if (n <= 0) return;
      long off = 0;
      while (off + static_cast<long>(sizeof(inotify_event)) <= n) {
        inotify_event ev;
        std::memcpy(&ev, buf + off, sizeof ev);
        const char* name = buf + off + sizeof(inotify_event);
        const long next = off + static_cast<long>(sizeof(inotify_event)) + static_cast<long>(ev.len);
        if (next > n) break;
        const std::string entry = ev.len > 0 ? std::string(name, strnlen(name, ev.len)) : std::string();
        off = next;
        if (ev.mask & IN_Q_OVERFLOW) {
          rescan();
          continue;
        }
        if (!(ev.mask & kWatchMask) || entry.empty()) continue;
        if (!only_path_.empty() ? entry != only_name_ : eventNumber(entry) < 0) continue;
        // EACCES right after IN_CREATE is normal (udev sets the permissions next: IN_ATTRIB).
        tryOpen(watch_dir_ == "/" ? "/" + entry : watch_dir_ + "/" + entry, !only_path_.empty(), nullptr);
      }
    }
  }

  void rescan() {
    if (!only_path_.empty()) {
      tryOpen(only_path_, true, nullptr);
      return;
    }
    for (const std::string& path : listEventDevices(sys_, watch_dir_)) tryOpen(path, false, nullptr);
  }

  void pumpDevice(Device& d) {
    RawEvent batch[kBatch];
    for (int round = 0; round < kMaxReadsPerPump && d.fd >= 0; ++round) {
      const int n = readEvents(sys_, d.fd, batch, kBatch);
      if (n == 0) return;
      if (n < 0) {
        lose(d, n);
        return;
      }
      const std::int64_t now = sys_.nowUs(CLOCK_MONOTONIC);
      const std::int64_t offset = d.realtime ? sys_.nowUs(CLOCK_REALTIME) - now : 0;
      for (int i = 0; i < n; ++i) {
        RawEvent e = batch[i];
        e.t_us = std::min(e.t_us - offset, now);
        enqueue(d, d.decoder->feed(e));
        if (d.decoder->takeResync()) {
          drain(d);  // the rest of this batch and what is queued are older than the state
          if (d.fd >= 0) resync(d);
          break;
        }
      }
    }
  }

  void drain(Device& d) {
    RawEvent batch[kBatch];
    for (int round = 0; round < kMaxReadsPerPump; ++round) {
      const int n = readEvents(sys_, d.fd, batch, kBatch);
      if (n == 0) return;
      if (n < 0) {
        lose(d, n);
        return;
      }
    }
  }

  void resync(Device& d) {
    DeviceState state;
    const int r = queryState(sys_, d.fd, d.caps, state);
    if (r < 0) {
      lose(d, r);
      return;
    }
    enqueue(d, d.decoder->resync(state, sys_.nowUs(CLOCK_MONOTONIC)));
  }

  void lose(Device& d, int err) {
    enqueue(d, d.decoder->cancelAll(sys_.nowUs(CLOCK_MONOTONIC)));
    sys_.close(d.fd);
    d.fd = -1;
    d.gone = true;
    warn(d.path + ": " + errnoText(err) + "; its contacts are cancelled until the device is back");
  }

  void enqueue(const Device& d, std::span<const TouchEvent> events) {
    for (TouchEvent e : events) {
      if (e.kind == TouchKind::KeyForward || e.kind == TouchKind::KeyBack) {
        push(e);
        continue;
      }
      int g = -1;
      if (e.kind == TouchKind::Down) {
        if (e.slot >= 0 && e.slot < input::kTouchSlots && owners_[static_cast<std::size_t>(e.slot)].device < 0)
          g = e.slot;
        for (int i = 0; g < 0 && i < input::kTouchSlots; ++i)
          if (owners_[static_cast<std::size_t>(i)].device < 0) g = i;
        if (g < 0) continue;  // every output slot is taken: this contact is ignored
        owners_[static_cast<std::size_t>(g)] = {d.id, e.slot};
      } else {
        for (int i = 0; g < 0 && i < input::kTouchSlots; ++i)
          if (owners_[static_cast<std::size_t>(i)].device == d.id && owners_[static_cast<std::size_t>(i)].slot == e.slot)
            g = i;
        if (g < 0) continue;
        if (e.kind == TouchKind::Up || e.kind == TouchKind::Cancel) owners_[static_cast<std::size_t>(g)] = {};
      }
      e.slot = g;
      push(e);
    }
  }

  void push(const TouchEvent& e) {
    if (count_ == queue_.size()) {
      // Nobody has read for a long while: a move can go (the next event carries the position);
      // else make room by dropping the oldest move.
      if (e.kind == TouchKind::Move) return;
      if (!dropOldestMove()) {
        if (!warned_full_) warn("touch: event queue full; events dropped");
        warned_full_ = true;
        return;
      }
    }
    queue_[(head_ + count_) % queue_.size()] = e;
    ++count_;
  }

  bool dropOldestMove() {
    for (std::size_t i = 0; i < count_; ++i) {
      const std::size_t at = (head_ + i) % queue_.size();
      if (queue_[at].kind != TouchKind::Move) continue;
      for (std::size_t j = i; j + 1 < count_; ++j)
        queue_[(head_ + j) % queue_.size()] = queue_[(head_ + j + 1) % queue_.size()];
      --count_;
      return true;
    }
    return false;
  }

  EvdevSys& sys_;
  std::string only_path_, only_name_, watch_dir_;
  PanelTransform transform_;
  Warn warn_;
  int inotify_fd_ = -1;
  std::vector<std::unique_ptr<Device>> devices_;
  int next_id_ = 0;
  std::array<Owner, input::kTouchSlots> owners_{};
  std::array<TouchEvent, 4096> queue_{};
  std::size_t head_ = 0, count_ = 0;
  bool warned_full_ = false;
};

}  // namespace

std::unique_ptr<DeviceTouchSource> openDeviceTouchSource(EvdevSys& sys, const std::string& touch_path,
                                                         const PanelTransform& transform,
                                                         DeviceTouchSource::Warn warn, const std::string& dir) {
  auto source = std::make_unique<EvdevTouchSource>(sys, touch_path, transform, std::move(warn), dir);
  source->start();
  return source;
}

}  // namespace folio::platform::evdev

namespace folio::platform {

std::unique_ptr<DeviceTouchSource> DeviceTouchSource::open(const std::string& touch_path,
                                                           const PanelTransform& transform, Warn warn) {
  return evdev::openDeviceTouchSource(evdev::linuxEvdevSys(), touch_path, transform, std::move(warn));
}

}  // namespace folio::platform
