// The SIGTERM/SIGINT stop flag: a signal ends the main loop instead of the process, the display is
// restored by the destructor, and a second signal kills a program that did not stop.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include "fake_drm.h"
#include "kms/kms_testing.h"
#include "kms/stop_signal.h"

namespace folio::test {
namespace {

TEST(StopSignal, SigtermSetsTheFlagInsteadOfKilling) {
  platform::installStopSignalHandlers();
  platform::clearStopRequest();
  EXPECT_FALSE(platform::stopRequested());
  raise(SIGTERM);
  EXPECT_TRUE(platform::stopRequested());
  platform::clearStopRequest();
  raise(SIGINT);
  EXPECT_TRUE(platform::stopRequested());
  platform::clearStopRequest();
}

TEST(StopSignal, MainLoopStopsAndTheDisplayIsRestored) {
  const drmModeModeInfo console = fakeMode(1404, 1872, 85, true);
  FakeSystem sys;
  auto card = makeCard("/dev/dri/card0", {fakeConnector(11, "DSI-1", true, {console, fakeMode(702, 936, 60)})},
                       &console);
  sys.cards_.push_back(card);
  const CrtcInfo before = *card->crtc(50);
  auto log = std::make_shared<FakeSurfaceLog>();
  platform::installStopSignalHandlers();
  platform::clearStopRequest();
  int frames = 0;
  {
    platform::KmsOptions o;
    o.mode = "702x936";
    auto display = openKmsDisplayWith(sys, o, fakeSurfaces(log));
    while (!platform::stopRequested() && frames < 1000) {
      display->beginFrame();
      const Rect r{0, 0, 16, 16};
      ASSERT_TRUE(display->present(&r));
      if (++frames == 5) raise(SIGTERM);  // as if `kill` arrived mid-run
    }
    EXPECT_EQ(card->crtc(50)->mode.hdisplay, 702);
  }
  EXPECT_EQ(frames, 5);
  EXPECT_EQ(card->crtc(50)->fb_id, before.fb_id);
  EXPECT_TRUE(sameMode(card->crtc(50)->mode, before.mode));
  EXPECT_EQ(card->connectorsOn(50), std::vector<std::uint32_t>{11});
  platform::clearStopRequest();
}

// Not built under qemu-user, which hangs when a forked child dies of a signal (CMakeLists.txt);
// it runs on the host (and on a device).
#ifndef FOLIO_TEST_UNDER_QEMU_USER
TEST(StopSignalDeathTest, SecondSignalKills) {
  // fork only: the "threadsafe" style re-executes the binary, which fails under qemu-user.
  GTEST_FLAG_SET(death_test_style, "fast");
  EXPECT_EXIT(
      {
        platform::installStopSignalHandlers();
        platform::clearStopRequest();
        kill(getpid(), SIGTERM);  // kill(getpid()), not raise(): raise() in a child forked under
        kill(getpid(), SIGTERM);  // qemu-user may signal the wrong thread
        std::exit(0);             // not reached
      },
      testing::KilledBySignal(SIGTERM), "");
}
#endif

}  // namespace
}  // namespace folio::test
