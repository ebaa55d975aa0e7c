// Card, connector and mode choice against the fake DRM device, including the error lines.
#include <gtest/gtest.h>

#include "fake_drm.h"
#include "kms/kms_choice.h"
#include "kms/kms_display.h"
#include "kms/kms_testing.h"

namespace folio::test {
namespace {

using platform::KmsError;
using platform::KmsOptions;

std::string errorOf(FakeSystem& sys, const KmsOptions& options) {
  try {
    choose(sys, options);
  } catch (const KmsError& e) {
    return e.what();
  }
  return "";
}

// card0: an HDMI connector with nothing plugged in; card1: DSI-1 (e-ink panel) and HDMI-A-1.
FakeSystem twoCards() {
  FakeSystem sys;
  sys.cards_.push_back(makeCard("/dev/dri/card0", {fakeConnector(1, "HDMI-A-1", false, {})}));
  sys.cards_.push_back(makeCard(
      "/dev/dri/card1",
      {fakeConnector(11, "DSI-1", true, {fakeMode(1404, 1872, 85, true), fakeMode(1404, 1872, 50)}),
       fakeConnector(12, "HDMI-A-1", true,
                     {fakeMode(1280, 720, 60), fakeMode(1920, 1080, 60, true), fakeMode(1920, 1080, 30),
                      fakeMode(1920, 1080, 50)})}));
  return sys;
}

TEST(KmsChoice, DefaultsToFirstCardWithAConnectedConnectorAndItsPreferredMode) {
  FakeSystem sys = twoCards();
  const Selection s = choose(sys, {});
  EXPECT_EQ(s.device->path(), "/dev/dri/card1");
  EXPECT_EQ(s.connector.name, "DSI-1");
  EXPECT_EQ(s.mode.hdisplay, 1404);
  EXPECT_EQ(s.mode.vdisplay, 1872);
  EXPECT_EQ(modeRefreshHz(s.mode), 85);
  EXPECT_EQ(s.crtc_id, 50u);
  EXPECT_TRUE(s.atomic);
  EXPECT_EQ(s.plane_id, 60u) << "the primary plane, not the overlay";
  EXPECT_EQ(s.props.plane_damage_clips, static_cast<std::uint32_t>(kPlaneDamageClips));
}

TEST(KmsChoice, ConnectorByName) {
  FakeSystem sys = twoCards();
  KmsOptions o;
  o.connector = "HDMI-A-1";
  const Selection s = choose(sys, o);
  EXPECT_EQ(s.device->path(), "/dev/dri/card1") << "card0's HDMI-A-1 is not connected";
  EXPECT_EQ(s.connector.id, 12u);
  EXPECT_EQ(s.mode.hdisplay, 1920);
  EXPECT_EQ(modeRefreshHz(s.mode), 60);
}

TEST(KmsChoice, ModeByWxHAndRefresh) {
  FakeSystem sys = twoCards();
  KmsOptions o;
  o.connector = "HDMI-A-1";
  o.mode = "1280x720";
  Selection s = choose(sys, o);
  EXPECT_EQ(s.mode.hdisplay, 1280);
  EXPECT_EQ(s.mode.vdisplay, 720);
  o.mode = "1920x1080@30";
  s = choose(sys, o);
  EXPECT_EQ(s.mode.hdisplay, 1920);
  EXPECT_EQ(modeRefreshHz(s.mode), 30);
  o.mode = "1920x1080";  // several: the preferred one
  s = choose(sys, o);
  EXPECT_TRUE(s.mode.type & DRM_MODE_TYPE_PREFERRED);
}

TEST(KmsChoice, ModeThatDoesNotExistNamesItAndListsTheModes) {
  FakeSystem sys = twoCards();
  KmsOptions o;
  o.mode = "800x600";
  const std::string e = errorOf(sys, o);
  EXPECT_NE(e.find("DSI-1: no mode 800x600"), std::string::npos) << e;
  EXPECT_NE(e.find("1404x1872@85"), std::string::npos) << e;
  EXPECT_NE(e.find("1404x1872@50"), std::string::npos) << e;
  o.mode = "1404x1872@60";
  EXPECT_NE(errorOf(sys, o).find("no mode 1404x1872@60"), std::string::npos);
  for (const char* bad : {"1404", "1404x", "x1872", "1404x1872@", "1404x1872@0", "-1x5", "1404 x1872", "axb"}) {
    o.mode = bad;
    const std::string m = errorOf(sys, o);
    EXPECT_NE(m.find("expected WxH or WxH@R"), std::string::npos) << bad << " -> " << m;
  }
}

TEST(KmsChoice, ParseModeString) {
  int w = 0, h = 0, r = -1;
  ASSERT_TRUE(platform::parseModeString("1404x1872", &w, &h, &r));
  EXPECT_EQ(w, 1404);
  EXPECT_EQ(h, 1872);
  EXPECT_EQ(r, 0);
  ASSERT_TRUE(platform::parseModeString("800x480@60", &w, &h, &r));
  EXPECT_EQ(w, 800);
  EXPECT_EQ(h, 480);
  EXPECT_EQ(r, 60);
  for (const char* bad : {"", "x", "0x480", "800x0", "800x480@", "800x480@60Hz", "+800x480", "800X480"})
    EXPECT_FALSE(platform::parseModeString(bad, &w, &h, &r)) << bad;
}

TEST(KmsChoice, NoCard) {
  FakeSystem sys;
  EXPECT_NE(errorOf(sys, {}).find("no DRM card in /dev/dri"), std::string::npos);
  KmsOptions o;
  o.card = "/dev/dri/card7";
  const std::string e = errorOf(sys, o);
  EXPECT_NE(e.find("/dev/dri/card7: cannot open DRM card"), std::string::npos) << e;
}

TEST(KmsChoice, NoConnectedConnector) {
  FakeSystem sys;
  sys.cards_.push_back(makeCard("/dev/dri/card0", {fakeConnector(1, "HDMI-A-1", false, {}),
                                                    fakeConnector(2, "DSI-1", false, {})}));
  std::string e = errorOf(sys, {});
  EXPECT_NE(e.find("/dev/dri/card0: no connected connector"), std::string::npos) << e;
  EXPECT_NE(e.find("HDMI-A-1, DSI-1"), std::string::npos) << e;
  sys.cards_.push_back(makeCard("/dev/dri/card1", {}));
  e = errorOf(sys, {});
  EXPECT_NE(e.find("no DRM card with a connected connector"), std::string::npos) << e;
  EXPECT_NE(e.find("/dev/dri/card0, /dev/dri/card1"), std::string::npos) << e;
}

TEST(KmsChoice, NamedConnectorMissingOrUnplugged) {
  FakeSystem sys = twoCards();
  KmsOptions o;
  o.card = "/dev/dri/card1";
  o.connector = "eDP-1";
  std::string e = errorOf(sys, o);
  EXPECT_NE(e.find("/dev/dri/card1: no connector eDP-1"), std::string::npos) << e;
  EXPECT_NE(e.find("DSI-1 (connected)"), std::string::npos) << e;
  o.card = "/dev/dri/card0";
  o.connector = "HDMI-A-1";
  e = errorOf(sys, o);
  EXPECT_NE(e.find("connector HDMI-A-1 is not connected"), std::string::npos) << e;
}

TEST(KmsChoice, SkipsCardsThatCannotBeOpened) {
  FakeSystem sys = twoCards();
  sys.unopenable.push_back("/dev/dri/card1");
  sys.cards_.push_back(makeCard("/dev/dri/card2", {fakeConnector(21, "DPI-1", true, {fakeMode(800, 480, 60)})}));
  const Selection s = choose(sys, {});
  EXPECT_EQ(s.device->path(), "/dev/dri/card2");
  EXPECT_EQ(s.connector.name, "DPI-1");
  EXPECT_EQ(s.mode.hdisplay, 800) << "no preferred mode: the first";
}

TEST(KmsChoice, ConnectedWithoutModes) {
  FakeSystem sys;
  sys.cards_.push_back(makeCard("/dev/dri/card0", {fakeConnector(1, "DSI-1", true, {})}));
  EXPECT_NE(errorOf(sys, {}).find("DSI-1: connected but reports no modes"), std::string::npos);
}

TEST(KmsChoice, LegacyWhenAtomicCapRefusedOrForced) {
  FakeSystem sys = twoCards();
  sys.cards_[1]->accept_atomic_cap = false;
  Selection s = choose(sys, {});
  EXPECT_FALSE(s.atomic);
  EXPECT_EQ(s.plane_id, 0u);
  sys.cards_[1]->accept_atomic_cap = true;
  KmsOptions o;
  o.force_legacy = true;
  s = choose(sys, o);
  EXPECT_FALSE(s.atomic);
}

TEST(KmsChoice, OpenKmsDisplayWithThrowsTheSameErrors) {
  FakeSystem sys;
  auto log = std::make_shared<FakeSurfaceLog>();
  EXPECT_THROW(openKmsDisplayWith(sys, {}, fakeSurfaces(log)), KmsError);
  EXPECT_EQ(log->swaps, 0);
}

}  // namespace
}  // namespace folio::test

namespace folio::test {
namespace {

TEST(KmsChoice, DescribeCardsListsConnectorsAndModesWithoutTouchingTheDisplay) {
  FakeSystem sys = twoCards();
  sys.unopenable.push_back("/dev/dri/card0");
  const std::string text = describeCards(sys);
  EXPECT_NE(text.find("/dev/dri/card0: cannot open: Permission denied\n"), std::string::npos) << text;
  EXPECT_NE(text.find("/dev/dri/card1:\n  DSI-1 connected 1404x1872@85* 1404x1872@50\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  HDMI-A-1 connected 1280x720@60 1920x1080@60* 1920x1080@30 1920x1080@50\n"),
            std::string::npos)
      << text;
  EXPECT_TRUE(sys.cards_[1]->commits.empty());
  EXPECT_EQ(sys.cards_[1]->legacy_setcrtc_calls, 0);
  FakeSystem none;
  EXPECT_EQ(describeCards(none), "no DRM card in /dev/dri\n");
}

}  // namespace
}  // namespace folio::test
