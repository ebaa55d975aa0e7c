// The live-device layer against a fake kernel (fake_evdev.h): discovery, the ioctls, the
// first frame's slot, SYN_DROPPED resync, ENODEV and reopen through inotify, EVIOCSCLOCKID and
// timestamps, batched reads, several devices.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/error.h"
#include "evdev_test_util.h"
#include "fake_evdev.h"
#include "support/alloc_counter.h"
#include "platform/linux/evdev/evdev_device.h"
#include "platform/linux/evdev/recording.h"

namespace folio::test {
namespace {

using platform::DeviceTouchSource;
using platform::evdev::openDeviceTouchSource;

constexpr std::int64_t kStartUs = 5'000'000'000;  // FakeEvdev's CLOCK_MONOTONIC at the start

struct Rig {
  FakeEvdev sys;
  std::vector<std::string> warnings;
  std::unique_ptr<DeviceTouchSource> source;

  void open(const std::string& path = "") {
    source = openDeviceTouchSource(
        sys, path, {}, [this](const std::string& line) { warnings.push_back(line); }, "/dev/input");
  }
  void at(double ms) { sys.mono_us = kStartUs + static_cast<std::int64_t>(ms * 1000.0); }
  // pump(), then everything read so far, times in ms from the start.
  std::string pump() {
    source->pump();
    input::TouchEvent buf[512];
    const int n = source->read(1e300, buf, 512);
    std::vector<input::TouchEvent> v(buf, buf + n);
    for (auto& e : v) e.t_ms -= kStartUs / 1000.0;
    return text(v);
  }
  int fds() const {
    int f[16];
    return source->pollFds(f, 16);
  }
  void frame(FakeDevice& d, std::initializer_list<std::pair<unsigned, int>> abs) {
    for (const auto& [code, value] : abs) sys.emit(d, EV_ABS, code, value);
    sys.emit(d, EV_SYN, SYN_REPORT, 0);
  }
};

DeviceCaps keyboard() {
  DeviceCaps c = basePanel("keyboard");
  c.props.reset();
  for (unsigned code : {KEY_A, KEY_B, KEY_PAGEUP, KEY_PAGEDOWN}) c.set(EV_KEY, code);
  return c;
}

DeviceCaps mouse() {
  DeviceCaps c = basePanel("mouse");
  c.props.reset();
  c.set(EV_KEY, BTN_LEFT);
  c.set(EV_REL, REL_X);
  c.set(EV_REL, REL_Y);
  return c;
}

DeviceCaps touchpad() {
  DeviceCaps c = panelB(5);
  c.name = "touchpad";
  c.props.reset();
  c.props.set(INPUT_PROP_POINTER);
  c.set(EV_KEY, BTN_TOOL_FINGER);
  return c;
}

DeviceCaps accelerometer() {
  DeviceCaps c = basePanel("accelerometer");
  c.props.reset();
  c.props.set(INPUT_PROP_ACCELEROMETER);
  axis(c, ABS_X, -512, 512);
  axis(c, ABS_Y, -512, 512);
  axis(c, ABS_Z, -512, 512);
  c.set(EV_KEY, BTN_TOUCH);
  return c;
}

TEST(EvdevDevice, InputEventLayoutOfThisPlatform) {
  // 24 bytes where long is 64-bit (aarch64, x86-64), 16 on 32-bit ARM: readEvents uses the
  // platform's struct and input_event_sec/usec, and so does the fake.
  EXPECT_EQ(sizeof(input_event), sizeof(long) == 8 ? 24u : 16u);
}

TEST(EvdevDevice, DiscoveryTakesTouchAndPageKeyDevicesOnly) {
  Rig r;
  r.sys.add("/dev/input/event0", keyboard());
  r.sys.add("/dev/input/event1", mouse());
  auto touch = r.sys.add("/dev/input/event2", panelB());
  r.sys.add("/dev/input/event3", touchpad());
  r.sys.add("/dev/input/event10", accelerometer());
  r.open();
  EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
  EXPECT_EQ(r.sys.watched, "/dev/input");
  EXPECT_EQ(r.fds(), 3);  // inotify, event0 (page keys), event2 (touch)
  EXPECT_EQ(touch->opens, 1);
  // The touch fd is non-blocking and read in batches; the keyboard gives page keys.
  r.sys.emit(*r.sys.devices[0], EV_KEY, KEY_PAGEDOWN, 1);
  r.sys.emit(*r.sys.devices[0], EV_SYN, SYN_REPORT, 0);
  EXPECT_EQ(r.pump(), "0 key forward\n");

  // A panel that appears later is added through the inotify watch.
  auto later = r.sys.add("/dev/input/event4", panelB());
  r.sys.notify(*later, IN_CREATE);
  EXPECT_EQ(r.pump(), "");
  EXPECT_EQ(r.fds(), 4);
  r.at(5);
  r.frame(*later, {{ABS_MT_TRACKING_ID, 1}, {ABS_MT_POSITION_X, 100}, {ABS_MT_POSITION_Y, 200}});
  EXPECT_EQ(r.pump(), "5 down 0 0.1 0.2\n");
}

TEST(EvdevDevice, NoDeviceYetIsAWarningNotAnError) {
  Rig r;
  r.open();
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("no touch device"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(r.fds(), 1);
  auto d = r.sys.add("/dev/input/event7", panelSingle());
  r.sys.notify(*d, IN_CREATE);
  r.pump();
  EXPECT_EQ(r.fds(), 2);
}

TEST(EvdevDevice, AnExplicitPathMustBeATouchOrPageKeyDevice) {
  Rig r;
  r.sys.add("/dev/input/event1", mouse());
  r.sys.add("/dev/input/event3", touchpad());
  try {
    r.open("/dev/input/event1");
    FAIL() << "a mouse was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/dev/input/event1: not a touch device: \"mouse\" has no touch axes and no page keys");
  }
  try {
    r.open("/dev/input/event9");
    FAIL() << "a missing node was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/input/event9: cannot open: No such file or directory");
  }
  r.open("/dev/input/event3");  // discovery skips touchpads; asked for by name, it is taken
  EXPECT_EQ(r.fds(), 2);
}

TEST(EvdevDevice, FirstFrameSlotAndContactsAlreadyDownComeFromTheIoctls) {
  Rig r;
  auto d = r.sys.add("/dev/input/event0", panelB());
  // Before we open: a finger rests in slot 2 and the kernel's current slot is 2.
  r.sys.lose(*d, EV_ABS, ABS_MT_SLOT, 2);
  r.sys.lose(*d, EV_ABS, ABS_MT_TRACKING_ID, 9);
  r.sys.lose(*d, EV_ABS, ABS_MT_POSITION_X, 400);
  r.sys.lose(*d, EV_ABS, ABS_MT_POSITION_Y, 600);
  r.open();
  EXPECT_EQ(r.pump(), "0 down 2 0.4 0.6\n");
  const auto& log = r.sys.log;
  EXPECT_NE(std::find(log.begin(), log.end(), "EVIOCGABS " + std::to_string(ABS_MT_SLOT)), log.end());
  EXPECT_NE(std::find(log.begin(), log.end(), "EVIOCGMTSLOTS " + std::to_string(ABS_MT_TRACKING_ID)), log.end());
  r.at(10);
  r.frame(*d, {{ABS_MT_POSITION_X, 450}});  // no ABS_MT_SLOT: still slot 2
  EXPECT_EQ(r.pump(), "10 move 2 0.45 0.6\n");
}

TEST(EvdevDevice, SynDroppedMidDragWhileASecondFingerHoldsAPage) {
  Rig r;
  auto d = r.sys.add("/dev/input/event0", panelB());
  r.open();
  r.at(0);
  r.frame(*d, {{ABS_MT_SLOT, 0}, {ABS_MT_TRACKING_ID, 1}, {ABS_MT_POSITION_X, 100}, {ABS_MT_POSITION_Y, 100}});
  r.at(10);
  r.frame(*d, {{ABS_MT_SLOT, 1}, {ABS_MT_TRACKING_ID, 2}, {ABS_MT_POSITION_X, 500}, {ABS_MT_POSITION_Y, 500}});
  EXPECT_EQ(r.pump(), "0 down 0 0.1 0.1\n10 down 1 0.5 0.5\n");

  // The drag goes on while nobody reads; the client buffer overflows.
  r.at(20);
  r.frame(*d, {{ABS_MT_POSITION_X, 550}});
  r.sys.overflow(*d);
  r.sys.lose(*d, EV_ABS, ABS_MT_POSITION_X, 600);  // finger 1 drags on, then lifts
  r.sys.lose(*d, EV_ABS, ABS_MT_TRACKING_ID, -1);
  r.sys.lose(*d, EV_ABS, ABS_MT_SLOT, 0);  // the holding finger jitters
  r.sys.lose(*d, EV_ABS, ABS_MT_POSITION_X, 105);
  r.sys.lose(*d, EV_ABS, ABS_MT_SLOT, 2);  // a third finger lands
  r.sys.lose(*d, EV_ABS, ABS_MT_TRACKING_ID, 3);
  r.sys.lose(*d, EV_ABS, ABS_MT_POSITION_X, 800);
  r.sys.emit(*d, EV_ABS, ABS_MT_POSITION_Y, 810);  // the tail of the frame after SYN_DROPPED
  r.sys.emit(*d, EV_SYN, SYN_REPORT, 0);
  r.frame(*d, {{ABS_MT_POSITION_X, 820}});  // queued, but older than the state read next
  r.at(30);
  const std::size_t log_before = r.sys.log.size();
  // Finger 0 stays down (one Move, no Up/Down); finger 1 lifted where the kernel last saw it;
  // finger 2 is new.
  EXPECT_EQ(r.pump(), "30 up 1 0.6 0.5\n30 move 0 0.105 0.1\n30 down 2 0.82 0.81\n");
  const std::vector<std::string> calls(r.sys.log.begin() + static_cast<long>(log_before), r.sys.log.end());
  EXPECT_NE(std::find(calls.begin(), calls.end(), "EVIOCGKEY"), calls.end());
  EXPECT_NE(std::find(calls.begin(), calls.end(), "EVIOCGMTSLOTS " + std::to_string(ABS_MT_POSITION_X)), calls.end());

  // Afterwards the stream is a normal one again, in the kernel's current slot (2).
  r.at(40);
  r.frame(*d, {{ABS_MT_SLOT, 0}, {ABS_MT_POSITION_X, 110}});
  r.at(50);
  r.frame(*d, {{ABS_MT_TRACKING_ID, -1}});
  EXPECT_EQ(r.pump(), "40 move 0 0.11 0.1\n50 up 0 0.11 0.1\n");
}

TEST(EvdevDevice, SynDroppedWithAReplacedTrackingId) {
  Rig r;
  auto d = r.sys.add("/dev/input/event0", panelB());
  r.open();
  r.frame(*d, {{ABS_MT_SLOT, 1}, {ABS_MT_TRACKING_ID, 2}, {ABS_MT_POSITION_X, 500}, {ABS_MT_POSITION_Y, 500}});
  EXPECT_EQ(r.pump(), "0 down 1 0.5 0.5\n");
  r.sys.overflow(*d);
  r.sys.lose(*d, EV_ABS, ABS_MT_TRACKING_ID, -1);
  r.sys.lose(*d, EV_ABS, ABS_MT_TRACKING_ID, 4);
  r.sys.lose(*d, EV_ABS, ABS_MT_POSITION_X, 300);
  r.sys.lose(*d, EV_ABS, ABS_MT_POSITION_Y, 300);
  r.sys.emit(*d, EV_SYN, SYN_REPORT, 0);
  r.at(10);
  EXPECT_EQ(r.pump(), "10 up 1 0.5 0.5\n10 down 1 0.3 0.3\n");
}

TEST(EvdevDevice, EnodevCancelsThenTheDeviceComesBack) {
  Rig r;
  auto d = r.sys.add("/dev/input/event0", panelB());
  r.open();
  r.frame(*d, {{ABS_MT_TRACKING_ID, 1}, {ABS_MT_POSITION_X, 200}, {ABS_MT_POSITION_Y, 200}});
  EXPECT_EQ(r.pump(), "0 down 0 0.2 0.2\n");
  EXPECT_EQ(r.fds(), 2);

  r.at(10);
  r.sys.unplug(*d);  // or suspend took it away
  EXPECT_EQ(r.pump(), "10 cancel 0 0.2 0.2\n");  // no release: the page falls, never a flick
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], "/dev/input/event0: No such device; its contacts are cancelled until the device is back");
  EXPECT_EQ(r.fds(), 1);
  EXPECT_EQ(r.pump(), "");

  // It comes back (after resume), first without permission (udev has not run yet), with a
  // finger already on it; a fresh device's state.
  d->state = DeviceState{};
  d->state.slots[0].fill(-1);
  d->cur_slot = 0;
  r.sys.lose(*d, EV_ABS, ABS_MT_TRACKING_ID, 5);
  r.sys.lose(*d, EV_ABS, ABS_MT_POSITION_X, 300);
  r.sys.lose(*d, EV_ABS, ABS_MT_POSITION_Y, 300);
  d->open_errno = EACCES;
  r.at(20);
  r.sys.replug(*d, IN_CREATE);
  EXPECT_EQ(r.pump(), "");
  EXPECT_EQ(r.fds(), 1);
  d->open_errno = 0;
  r.at(30);
  r.sys.notify(*d, IN_ATTRIB);
  EXPECT_EQ(r.pump(), "30 down 0 0.3 0.3\n");  // reopened and resynced
  EXPECT_EQ(d->opens, 2);
  EXPECT_EQ(d->clock, CLOCK_MONOTONIC);
  r.at(40);
  r.frame(*d, {{ABS_MT_POSITION_X, 350}});
  EXPECT_EQ(r.pump(), "40 move 0 0.35 0.3\n");
}

TEST(EvdevDevice, RevokedFdIsCancelledAndReopenedOnAttribChange) {
  Rig r;
  auto d = r.sys.add("/dev/input/event5", panelSingle());
  r.open("/dev/input/event5");
  EXPECT_EQ(r.sys.watched, "/dev/input");
  r.sys.emit(*d, EV_ABS, ABS_X, 500);
  r.sys.emit(*d, EV_KEY, BTN_TOUCH, 1);
  r.sys.emit(*d, EV_SYN, SYN_REPORT, 0);
  EXPECT_EQ(r.pump(), "0 down 0 0.5 0\n");
  r.sys.revoke(*d);  // logind: the node stays, the fd is dead
  EXPECT_EQ(r.pump(), "0 cancel 0 0.5 0\n");
  r.sys.lose(*d, EV_KEY, BTN_TOUCH, 0);
  r.sys.notify(*d, IN_ATTRIB);  // the session is back: the ACL changes
  EXPECT_EQ(r.pump(), "");
  EXPECT_EQ(d->opens, 2);
  EXPECT_EQ(r.fds(), 2);
}

TEST(EvdevDevice, RealtimeStampsAreConvertedWhenTheClockIsRefused) {
  Rig r;
  auto d = r.sys.add("/dev/input/event0", panelB());
  d->refuse_clock = true;
  r.open();
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "/dev/input/event0: EVIOCSCLOCKID(CLOCK_MONOTONIC) refused (Invalid argument); its CLOCK_REALTIME "
            "timestamps are converted");
  EXPECT_EQ(d->clock, CLOCK_REALTIME);
  r.at(100);
  r.frame(*d, {{ABS_MT_TRACKING_ID, 1}, {ABS_MT_POSITION_X, 100}, {ABS_MT_POSITION_Y, 100}});
  EXPECT_EQ(r.pump(), "100 down 0 0.1 0.1\n");
  // A stamp one second in the future and one going backwards: clamped to now and to the last.
  input_event e{};
  const std::int64_t future = r.sys.mono_us + r.sys.real_offset_us + 1'000'000;
  e.input_event_sec = static_cast<decltype(e.input_event_sec)>(future / 1'000'000);
  e.input_event_usec = static_cast<decltype(e.input_event_usec)>(future % 1'000'000);
  e.type = EV_ABS;
  e.code = ABS_MT_POSITION_X;
  e.value = 200;
  r.sys.queueRaw(*d, e);
  e.type = EV_SYN;
  e.code = SYN_REPORT;
  e.value = 0;
  r.sys.queueRaw(*d, e);
  const std::int64_t past = r.sys.mono_us + r.sys.real_offset_us - 50'000;
  e.input_event_sec = static_cast<decltype(e.input_event_sec)>(past / 1'000'000);
  e.input_event_usec = static_cast<decltype(e.input_event_usec)>(past % 1'000'000);
  e.type = EV_ABS;
  e.code = ABS_MT_POSITION_X;
  e.value = 300;
  r.sys.queueRaw(*d, e);
  e.type = EV_SYN;
  e.code = SYN_REPORT;
  e.value = 0;
  r.sys.queueRaw(*d, e);
  r.at(120);
  EXPECT_EQ(r.pump(), "120 move 0 0.2 0.1\n120 move 0 0.3 0.1\n");
}

TEST(EvdevDevice, ReadsInBatchesUntilEmpty) {
  Rig r;
  auto d = r.sys.add("/dev/input/event0", panelB());
  r.open();
  r.frame(*d, {{ABS_MT_TRACKING_ID, 1}, {ABS_MT_POSITION_X, 0}, {ABS_MT_POSITION_Y, 0}});
  for (int i = 1; i <= 300; ++i) r.frame(*d, {{ABS_MT_POSITION_X, i}});
  const int reads_before = r.sys.reads;
  const std::string out = r.pump();
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 301);
  EXPECT_LE(r.sys.reads - reads_before, 12);  // 606 events, 64 a read
  EXPECT_NE(out.find("0 move 0 0.3 0\n"), std::string::npos);
}

TEST(EvdevDevice, TwoPanelsShareTheOutputSlots) {
  Rig r;
  auto a = r.sys.add("/dev/input/event0", panelB());
  auto b = r.sys.add("/dev/input/event1", panelSingle());
  r.open();
  r.frame(*a, {{ABS_MT_TRACKING_ID, 1}, {ABS_MT_POSITION_X, 100}, {ABS_MT_POSITION_Y, 100}});
  r.sys.emit(*b, EV_ABS, ABS_X, 900);
  r.sys.emit(*b, EV_KEY, BTN_TOUCH, 1);
  r.sys.emit(*b, EV_SYN, SYN_REPORT, 0);
  EXPECT_EQ(r.pump(), "0 down 0 0.1 0.1\n0 down 1 0.9 0\n");
  r.sys.emit(*b, EV_KEY, BTN_TOUCH, 0);
  r.sys.emit(*b, EV_SYN, SYN_REPORT, 0);
  r.frame(*a, {{ABS_MT_TRACKING_ID, -1}});
  EXPECT_EQ(r.pump(), "0 up 0 0.1 0.1\n0 up 1 0.9 0\n");
}

TEST(EvdevDevice, WithoutInotifyItWarnsAndStillReads) {
  Rig r;
  r.sys.inotify_ok = false;
  auto d = r.sys.add("/dev/input/event0", panelB());
  r.open();
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("no inotify watch"), std::string::npos);
  EXPECT_EQ(r.fds(), 1);
  r.frame(*d, {{ABS_MT_TRACKING_ID, 1}, {ABS_MT_POSITION_X, 100}, {ABS_MT_POSITION_Y, 100}});
  EXPECT_EQ(r.pump(), "0 down 0 0.1 0.1\n");
}

TEST(EvdevDevice, PumpAndReadAllocateNothing) {
  Rig r;
  auto d = r.sys.add("/dev/input/event0", panelB());
  r.open();
  r.frame(*d, {{ABS_MT_TRACKING_ID, 1}, {ABS_MT_POSITION_X, 0}, {ABS_MT_POSITION_Y, 0}});
  for (int i = 1; i <= 200; ++i) r.frame(*d, {{ABS_MT_SLOT, i % 2}, {ABS_MT_TRACKING_ID, i % 5 ? 1 + i % 2 : -1}, {ABS_MT_POSITION_X, i}});
  input::TouchEvent buf[512];
  const long before = allocationCount();
  r.source->pump();
  const int n = r.source->read(1e300, buf, 512);
  EXPECT_EQ(allocationCount() - before, 0);
  EXPECT_GT(n, 200);
}

TEST(EvdevDevice, RecordWritesWholeFramesThatDecodeBack) {
  FakeEvdev sys;
  auto d = sys.add("/dev/input/event0", panelB());
  sys.lose(*d, EV_ABS, ABS_MT_SLOT, 2);  // the kernel's current slot: the description's Value
  const int fd = sys.open(d->path);
  ASSERT_GE(fd, 0);
  sys.mono_us += 1'000'000;
  sys.emit(*d, EV_ABS, ABS_MT_TRACKING_ID, 1);
  sys.emit(*d, EV_ABS, ABS_MT_POSITION_X, 250);
  sys.emit(*d, EV_ABS, ABS_MT_POSITION_Y, 500);
  sys.emit(*d, EV_SYN, SYN_REPORT, 0);
  sys.mono_us += 12'500;
  sys.emit(*d, EV_ABS, ABS_MT_TRACKING_ID, -1);
  sys.emit(*d, EV_SYN, SYN_REPORT, 0);
  sys.emit(*d, EV_ABS, ABS_MT_POSITION_X, 300);  // a frame cut by the end of the recording
  std::string out;
  const int r = platform::evdev::recordDevice(
      sys, fd, d->path, [&] { return d->queue.empty(); }, [&](const std::string& s) { out += s; });
  EXPECT_EQ(r, 0);
  EXPECT_NE(out.find("# Recorded by folio-touch record from /dev/input/event0\n"), std::string::npos);
  EXPECT_NE(out.find("E: 0.012500 0000 0000 0000"), std::string::npos) << out;
  const auto decoded = platform::evdev::decodeRecording(out, "rec.evemu", {});
  EXPECT_EQ(text(decoded.events), "0 down 2 0.25 0.5\n12.5 up 2 0.25 0.5\n");

  sys.unplug(*d);
  EXPECT_EQ(platform::evdev::recordDevice(
                sys, fd, d->path, [] { return false; }, [](const std::string&) {}),
            -ENODEV);
}

}  // namespace
}  // namespace folio::test
