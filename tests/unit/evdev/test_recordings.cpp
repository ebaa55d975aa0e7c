// Public evemu recordings of real panels (tests/data/evemu, origins in SOURCES.md) through the
// decoder: each gives the contacts it shows, inside [0, 1], never NaN, every contact lifted, and
// folio-touch's script of it parses as a gesture script.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/ini.h"
#include "evdev_test_util.h"
#include "input/gesture_script.h"
#include "platform/linux/evdev/recording.h"
#include "platform/linux/evdev/touch_input.h"

namespace folio::test {
namespace {

using input::TouchKind;
using platform::evdev::decodeRecording;
using platform::evdev::Protocol;

struct Recording {
  const char* file;
  Protocol protocol;
  int contacts;        // as the recording's name says and its tracking ids / buttons count
  int max_at_once;     // fingers down together
  const char* first;   // the first decoded line
};

const Recording kRecordings[] = {
    {"atmel-maxtouch.2-fingers-touch-release.evemu", Protocol::MultitouchB, 2, 2, "0 down 0 0.674593 0.348643\n"},
    {"atmel-maxtouch.1-finger-fast-taps.evemu", Protocol::MultitouchB, 9, 1, nullptr},
    {"ep0430m09.2-fingers-touch-release.evemu", Protocol::MultitouchB, 2, 2, nullptr},
    {"quanta-optical.touch-hover.evemu", Protocol::MultitouchB, 1, 1, nullptr},
    {"n-trig.2-fingers-touch-release.evemu", Protocol::MultitouchA, 2, 2, nullptr},
    // A pen that hovers before and after one tap: one contact, not three.
    {"wacom-intuos4-6x9.stylus-tap.evemu", Protocol::Single, 1, 1, "140.1 down 0 0.435442 0.386936\n"},
    // An absolute pointer moved and scrolled, never clicked: no contact.
    {"qemu-usb-tablet.scroll-up-down.evemu", Protocol::Single, 0, 0, nullptr},
};

class EvdevPublicRecording : public ::testing::TestWithParam<Recording> {};

TEST_P(EvdevPublicRecording, DecodesToSaneContacts) {
  const Recording& want = GetParam();
  const std::string path = std::string(FOLIO_SOURCE_DIR) + "/tests/data/evemu/" + want.file;
  const auto r = decodeRecording(ini::readTextFile(path), path, {});
  EXPECT_EQ(r.protocol, want.protocol);
  EXPECT_GT(r.raw_events, 0);
  int downs = 0, down_now = 0, max_at_once = 0;
  std::map<int, bool> down;
  double t = 0.0;
  for (const input::TouchEvent& e : r.events) {
    EXPECT_TRUE(std::isfinite(e.t_ms) && e.t_ms >= t) << e.t_ms;
    t = e.t_ms;
    EXPECT_TRUE(std::isfinite(e.x) && e.x >= 0.0f && e.x <= 1.0f) << e.x;
    EXPECT_TRUE(std::isfinite(e.y) && e.y >= 0.0f && e.y <= 1.0f) << e.y;
    EXPECT_TRUE(e.slot >= 0 && e.slot < input::kTouchSlots);
    EXPECT_NE(e.kind, TouchKind::Cancel);
    if (e.kind == TouchKind::Down) {
      EXPECT_FALSE(down[e.slot]) << "slot " << e.slot << " down twice";
      down[e.slot] = true;
      ++downs;
      max_at_once = std::max(max_at_once, ++down_now);
    } else if (e.kind == TouchKind::Up) {
      EXPECT_TRUE(down[e.slot]);
      down[e.slot] = false;
      --down_now;
    } else {
      EXPECT_TRUE(down[e.slot]) << "a move of slot " << e.slot << ", which is up";
    }
  }
  EXPECT_EQ(downs, want.contacts);
  EXPECT_EQ(max_at_once, want.max_at_once);
  EXPECT_EQ(down_now, 0) << "a contact never lifted";
  if (want.first) {
    ASSERT_FALSE(r.events.empty());
    EXPECT_EQ(text({r.events.front()}), want.first);
  }
  // What folio-touch decode prints is a gesture script folio can replay.
  const auto parsed = input::parseGestureText(text(r.events), path);
  EXPECT_EQ(parsed.size(), r.events.size());
}

INSTANTIATE_TEST_SUITE_P(Recordings, EvdevPublicRecording, ::testing::ValuesIn(kRecordings),
                         [](const ::testing::TestParamInfo<Recording>& p) {
                           std::string name;
                           for (const char* c = p.param.file; *c && *c != '.'; ++c)
                             name += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
                           return name + "_" + std::to_string(p.index);
                         });

TEST(EvdevRecordingTransform, MirrorsTheSameContacts) {
  const std::string path = std::string(FOLIO_SOURCE_DIR) + "/tests/data/evemu/atmel-maxtouch.2-fingers-touch-release.evemu";
  const std::string text_in = ini::readTextFile(path);
  const auto plain = decodeRecording(text_in, path, {});
  PanelTransform t;
  t.swap_xy = t.invert_x = true;
  const auto turned = decodeRecording(text_in, path, t);
  ASSERT_EQ(plain.events.size(), turned.events.size());
  for (std::size_t i = 0; i < plain.events.size(); ++i) {
    EXPECT_FLOAT_EQ(turned.events[i].x, 1.0f - plain.events[i].y);
    EXPECT_FLOAT_EQ(turned.events[i].y, plain.events[i].x);
  }
}

TEST(EvdevOpenRecording, ReplaysTheDecodedEventsInVirtualTime) {
  const std::string path = std::string(FOLIO_SOURCE_DIR) + "/tests/data/evemu/ep0430m09.2-fingers-touch-release.evemu";
  PanelTransform t;
  t.invert_y = true;
  auto replay = platform::openRecording(path, t);
  const auto want = decodeRecording(ini::readTextFile(path), path, t).events;
  ASSERT_EQ(replay->events().size(), want.size());
  EXPECT_EQ(text(replay->events()), text(want));
  EXPECT_EQ(replay->lastEventMs(), want.back().t_ms);
  input::TouchEvent buf[64];
  EXPECT_EQ(replay->read(0.0, buf, 64), 2);  // both fingers land in the first frame (t = 0)
  EXPECT_EQ(buf[1].kind, TouchKind::Down);
  int n = 0;
  while (!replay->finished()) n += replay->read(1e9, buf, 64);
  EXPECT_EQ(n + 2, static_cast<int>(want.size()));
  try {
    platform::openRecording(path + ".missing", t);
    FAIL() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.file(), path + ".missing");
  }
}

}  // namespace
}  // namespace folio::test
