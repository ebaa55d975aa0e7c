// What the KMS display commits (atomic mode set, page flips with FB_DAMAGE_CLIPS), the legacy
// fallback, and the restore path, against the fake DRM device and a fake scanout surface.
#include <gtest/gtest.h>

#include <set>

#include "fake_drm.h"
#include "kms/kms_display.h"
#include "kms/kms_testing.h"

namespace folio::test {
namespace {

using reader::Display;
using platform::KmsError;
using platform::KmsOptions;

// One card: DSI-1 shows fbcon's framebuffer 42 at 1404x1872@85; HDMI-A-1 has a second mode.
struct Rig {
  FakeSystem sys;
  std::shared_ptr<FakeCard> card;
  std::shared_ptr<FakeSurfaceLog> surface = std::make_shared<FakeSurfaceLog>();
  drmModeModeInfo console_mode = fakeMode(1404, 1872, 85, true);
  CrtcInfo before;
  std::vector<std::uint32_t> connectors_before;

  Rig() {
    card = makeCard("/dev/dri/card0",
                    {fakeConnector(11, "DSI-1", true, {console_mode, fakeMode(702, 936, 85)})}, &console_mode);
    sys.cards_.push_back(card);
    before = *card->crtc(50);
    connectors_before = card->connectorsOn(50);
  }
  std::unique_ptr<Display> open(KmsOptions o = {}) { return openKmsDisplayWith(sys, o, fakeSurfaces(surface)); }

  // The CRTC shows exactly what it showed before we opened it.
  void expectRestored() const {
    const CrtcInfo& now = *card->crtc(50);
    EXPECT_EQ(now.fb_id, before.fb_id);
    EXPECT_EQ(now.mode_valid, before.mode_valid);
    EXPECT_EQ(now.x, before.x);
    EXPECT_EQ(now.y, before.y);
    if (before.mode_valid) {
      EXPECT_TRUE(sameMode(now.mode, before.mode)) << now.mode.hdisplay;
    }
    EXPECT_EQ(card->connectorsOn(50), connectors_before);
  }
  // Nothing of ours is left on the device.
  void expectNothingLeft() const {
    for (const auto& [fb, handle] : card->fbs) EXPECT_EQ(fb, 42u) << "framebuffer " << fb << " left behind";
    EXPECT_TRUE(card->blobs.empty()) << card->blobs.size() << " property blobs left behind";
    EXPECT_EQ(surface->locked, 0) << "scanout buffers still locked";
    EXPECT_TRUE(surface->destroyed);
  }
};

std::vector<drm_mode_rect> clipsOf(const FakeCommit& c) {
  std::uint64_t blob = 0;
  if (!c.has(60, kPlaneDamageClips, &blob) || !blob) return {};
  const std::vector<unsigned char>& bytes = c.blobs.at(static_cast<std::uint32_t>(blob));
  std::vector<drm_mode_rect> rects(bytes.size() / sizeof(drm_mode_rect));
  std::memcpy(rects.data(), bytes.data(), rects.size() * sizeof(drm_mode_rect));
  return rects;
}

TEST(KmsOutput, AtomicModeSetAtOpen) {
  Rig rig;
  KmsOptions o;
  o.mode = "702x936";
  auto display = rig.open(o);
  EXPECT_EQ(display->width(), 702);
  EXPECT_EQ(display->height(), 936);
  ASSERT_EQ(rig.card->commits.size(), 1u);
  const FakeCommit& c = rig.card->commits[0];
  EXPECT_TRUE(c.flags & DRM_MODE_ATOMIC_ALLOW_MODESET);
  std::uint64_t v = 0;
  ASSERT_TRUE(c.has(11, kConnCrtcId, &v));
  EXPECT_EQ(v, 50u);
  ASSERT_TRUE(c.has(50, kCrtcActive, &v));
  EXPECT_EQ(v, 1u);
  ASSERT_TRUE(c.has(50, kCrtcModeId, &v));
  drmModeModeInfo committed{};
  ASSERT_EQ(c.blobs.at(static_cast<std::uint32_t>(v)).size(), sizeof committed);
  std::memcpy(&committed, c.blobs.at(static_cast<std::uint32_t>(v)).data(), sizeof committed);
  EXPECT_EQ(committed.hdisplay, 702);
  EXPECT_EQ(committed.vdisplay, 936);
  ASSERT_TRUE(c.has(60, kPlaneFbId, &v));
  EXPECT_NE(v, 0u);
  EXPECT_NE(v, 42u);
  ASSERT_TRUE(c.has(60, kPlaneSrcW, &v));
  EXPECT_EQ(v, 702ull << 16) << "SRC_* are 16.16 fixed point";
  ASSERT_TRUE(c.has(60, kPlaneCrtcH, &v));
  EXPECT_EQ(v, 936u);
  EXPECT_FALSE(c.has(61, kPlaneFbId)) << "the overlay plane is left alone";
  EXPECT_EQ(rig.card->crtc(50)->mode.hdisplay, 702);
  EXPECT_EQ(rig.card->legacy_setcrtc_calls, 0);
}

TEST(KmsOutput, FlipCarriesTheDamageRectAsFbDamageClips) {
  Rig rig;
  auto display = rig.open();
  const Rect damage{100, 200, 300, 400};
  display->beginFrame();
  ASSERT_TRUE(display->present(&damage));
  const FakeCommit& c = rig.card->commits.back();
  EXPECT_EQ(c.flags, static_cast<std::uint32_t>(DRM_MODE_ATOMIC_NONBLOCK | DRM_MODE_PAGE_FLIP_EVENT));
  EXPECT_FALSE(c.flags & DRM_MODE_ATOMIC_ALLOW_MODESET) << "a flip is not a mode set";
  const std::vector<drm_mode_rect> clips = clipsOf(c);
  ASSERT_EQ(clips.size(), 1u);
  // drm_mode_rect: x1, y1 inclusive, x2, y2 exclusive.
  EXPECT_EQ(clips[0].x1, damage.x);
  EXPECT_EQ(clips[0].y1, damage.y);
  EXPECT_EQ(clips[0].x2, damage.right());
  EXPECT_EQ(clips[0].y2, damage.bottom());
  EXPECT_EQ(rig.card->pending_flips, 0) << "present waits for the flip event";
  std::uint64_t clip_blob = 0;
  ASSERT_TRUE(c.has(60, kPlaneDamageClips, &clip_blob));
  EXPECT_EQ(rig.card->blobs.count(static_cast<std::uint32_t>(clip_blob)), 0u)
      << "the clip blob is destroyed after the commit (the kernel keeps its own reference)";

  // Damage reaching past the screen is clipped to it; nullptr is the whole plane (no clips).
  const Rect past{1300, 1800, 500, 500};
  ASSERT_TRUE(display->present(&past));
  const std::vector<drm_mode_rect> clipped = clipsOf(rig.card->commits.back());
  ASSERT_EQ(clipped.size(), 1u);
  EXPECT_EQ(clipped[0].x2, 1404);
  EXPECT_EQ(clipped[0].y2, 1872);
  ASSERT_TRUE(display->present(nullptr));
  std::uint64_t v = 1;
  ASSERT_TRUE(rig.card->commits.back().has(60, kPlaneDamageClips, &v));
  EXPECT_EQ(v, 0u);
}

TEST(KmsOutput, FlipsCycleBuffersAndFramebuffersAreMadeOnce) {
  Rig rig;
  auto display = rig.open();
  std::set<std::uint64_t> fbs;
  for (int i = 0; i < 9; ++i) {
    display->beginFrame();
    const Rect r{i, i, 10, 10};
    ASSERT_TRUE(display->present(&r));
    std::uint64_t fb = 0;
    ASSERT_TRUE(rig.card->commits.back().has(60, kPlaneFbId, &fb));
    EXPECT_EQ(rig.card->crtc(50)->fb_id, fb);
    fbs.insert(fb);
  }
  EXPECT_EQ(fbs.size(), 3u) << "one framebuffer per buffer of the surface";
  EXPECT_EQ(rig.card->fbs.size(), 4u);  // fbcon's + ours
  EXPECT_LE(rig.surface->max_locked, 2) << "only the buffer on screen and the one being flipped to";
  EXPECT_EQ(rig.surface->locked, 1);
}

TEST(KmsOutput, EmptyDamageCommitsNothing) {
  Rig rig;
  auto display = rig.open();
  const std::size_t commits = rig.card->commits.size();
  const int swaps = rig.surface->swaps;
  const Rect nothing{10, 10, 0, 5}, off_screen{5000, 0, 10, 10};
  EXPECT_TRUE(display->present(&nothing));
  EXPECT_TRUE(display->present(&off_screen));
  EXPECT_EQ(rig.card->commits.size(), commits);
  EXPECT_EQ(rig.surface->swaps, swaps);
  const Rect some{0, 0, 1, 1};
  EXPECT_TRUE(display->present(&some));
  EXPECT_EQ(rig.card->commits.size(), commits + 1);
}

TEST(KmsOutput, PlaneWithoutDamageClipsGetsNone) {
  Rig rig;
  rig.card->plane_has_damage_clips = false;
  auto display = rig.open();
  const Rect r{1, 2, 3, 4};
  ASSERT_TRUE(display->present(&r));
  EXPECT_FALSE(rig.card->commits.back().has(60, kPlaneDamageClips));
}

TEST(KmsOutput, RestoresThePreviousCrtcStateOnDestruction) {
  Rig rig;
  {
    KmsOptions o;
    o.mode = "702x936";  // a different mode than the console's, so restoring is visible
    auto display = rig.open(o);
    for (int i = 0; i < 4; ++i) {
      const Rect r{0, 0, 64, 64};
      display->beginFrame();
      ASSERT_TRUE(display->present(&r));
    }
    EXPECT_NE(rig.card->crtc(50)->fb_id, 42u);
    EXPECT_EQ(rig.card->crtc(50)->mode.hdisplay, 702);
  }
  rig.expectRestored();
  rig.expectNothingLeft();
}

TEST(KmsOutput, RestoresAnOffCrtcToOff) {
  FakeSystem sys;
  auto card = makeCard("/dev/dri/card0", {fakeConnector(11, "DSI-1", true, {fakeMode(800, 600, 60, true)})});
  sys.cards_.push_back(card);
  auto log = std::make_shared<FakeSurfaceLog>();
  {
    auto display = openKmsDisplayWith(sys, {}, fakeSurfaces(log));
    EXPECT_TRUE(card->crtc(50)->mode_valid);
    EXPECT_EQ(card->connectorsOn(50), std::vector<std::uint32_t>{11});
  }
  EXPECT_FALSE(card->crtc(50)->mode_valid);
  EXPECT_EQ(card->crtc(50)->fb_id, 0u);
  EXPECT_TRUE(card->connectorsOn(50).empty());
  EXPECT_TRUE(card->fbs.empty());
  EXPECT_TRUE(card->blobs.empty());
}

TEST(KmsOutput, RestoresAfterAFlipThatIsStillPending) {
  Rig rig;
  KmsOptions o;
  o.flip_timeout_ms = 30;
  {
    auto display = rig.open(o);
    rig.card->deliver_flip_events = false;
    const Rect r{0, 0, 8, 8};
    EXPECT_FALSE(display->present(&r)) << "a flip that never completes is a failed present";
    rig.card->deliver_flip_events = true;  // it does complete later: restore waits for it
  }
  rig.expectRestored();
  rig.expectNothingLeft();
}

TEST(KmsOutput, KeepsWaitingForTheFlipWhenASignalInterrupts) {
  Rig rig;
  auto display = rig.open();
  rig.card->eintr_before_event = 2;
  const Rect r{0, 0, 8, 8};
  EXPECT_TRUE(display->present(&r));
  EXPECT_EQ(rig.card->pending_flips, 0);
}

TEST(KmsOutput, LegacyWhenTheAtomicCapIsRefused) {
  Rig rig;
  rig.card->accept_atomic_cap = false;
  {
    auto display = rig.open();
    EXPECT_EQ(rig.card->legacy_setcrtc_calls, 1);
    const Rect r{5, 5, 10, 10};
    ASSERT_TRUE(display->present(&r));
    ASSERT_TRUE(display->present(nullptr));
    EXPECT_EQ(rig.card->legacy_flips, 2);
    EXPECT_TRUE(rig.card->commits.empty());
    EXPECT_NE(rig.card->crtc(50)->fb_id, 42u);
  }
  rig.expectRestored();
  rig.expectNothingLeft();
}

TEST(KmsOutput, LegacyWhenAtomicCommitsAreRefused) {
  Rig rig;
  rig.card->refuse_atomic_commit = true;
  {
    KmsOptions o;
    o.mode = "702x936";
    auto display = rig.open(o);
    ASSERT_EQ(rig.card->commits.size(), 1u) << "one atomic mode set tried";
    EXPECT_EQ(rig.card->legacy_setcrtc_calls, 1) << "then drmModeSetCrtc";
    EXPECT_EQ(rig.card->crtc(50)->mode.hdisplay, 702);
    ASSERT_TRUE(display->present(nullptr));
    EXPECT_EQ(rig.card->legacy_flips, 1);
    EXPECT_EQ(rig.card->commits.size(), 1u) << "no more atomic commits once refused";
  }
  rig.expectRestored();
  rig.expectNothingLeft();
}

TEST(KmsOutput, ForcedLegacy) {
  Rig rig;
  KmsOptions o;
  o.force_legacy = true;
  {
    auto display = rig.open(o);
    ASSERT_TRUE(display->present(nullptr));
  }
  EXPECT_TRUE(rig.card->commits.empty());
  EXPECT_EQ(rig.card->legacy_flips, 1);
  rig.expectRestored();
}

TEST(KmsOutput, FailedModeSetThrowsWithTheDisplayUntouched) {
  Rig rig;
  rig.card->refuse_atomic_commit = true;
  rig.card->fail_setcrtc = true;
  try {
    rig.open();
    FAIL() << "no exception";
  } catch (const KmsError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/dri/card0: cannot set mode 1404x1872@85 on DSI-1"),
              std::string::npos)
        << e.what();
  }
  rig.card->fail_setcrtc = false;
  rig.expectRestored();
  rig.expectNothingLeft();
}

TEST(KmsOutput, NotTheDrmMasterSaysSo) {
  Rig rig;
  rig.card->refuse_atomic_commit = true;
  rig.card->setcrtc_error = -EACCES;
  try {
    rig.open();
    FAIL() << "no exception";
  } catch (const KmsError& e) {
    EXPECT_NE(std::string(e.what()).find("Permission denied (another program, e.g. a compositor, is the DRM master)"),
              std::string::npos)
        << e.what();
  }
  rig.card->setcrtc_error = 0;
  rig.expectRestored();
}

TEST(KmsOutput, SurfaceFailureThrowsWithTheDisplayUntouched) {
  Rig rig;
  const ScanoutFactory failing = [](DrmDevice& dev, int, int) -> std::unique_ptr<ScanoutSurface> {
    throw KmsError(dev.path() + ": EGL: no display on GBM");
  };
  try {
    openKmsDisplayWith(rig.sys, {}, failing);
    FAIL() << "no exception";
  } catch (const KmsError& e) {
    EXPECT_STREQ(e.what(), "/dev/dri/card0: EGL: no display on GBM");
  }
  rig.expectRestored();
  EXPECT_TRUE(rig.card->commits.empty());
}

}  // namespace
}  // namespace folio::test
