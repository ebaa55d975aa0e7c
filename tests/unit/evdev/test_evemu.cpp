// The evemu reader: the 1.1-1.3 formats, evemu-describe output, the description's "# Value"
// comments, and every malformed, truncated or garbled file rejected with file:line.
#include <gtest/gtest.h>

#include "core/error.h"
#include "evdev_test_util.h"
#include "platform/linux/evdev/evemu.h"
#include "platform/linux/evdev/recording.h"

namespace folio::test {
namespace {

using platform::evdev::decodeRecording;
using platform::evdev::evemuDescription;
using platform::evdev::EvemuReader;

// A small protocol-B panel in evemu 1.3 form, with the comment block evemu-record writes.
const char* kHeader =
    "# EVEMU 1.3\n"
    "# Input device name: \"tiny\"\n"
    "# Supported events:\n"
    "#   Event type 3 (EV_ABS)\n"
    "#     Event code 47 (ABS_MT_SLOT)\n"
    "#       Value      1\n"
    "#       Min        0\n"
    "#       Max        1\n"
    "N: tiny\n"
    "I: 0018 0000 0000 0000\n"
    "P: 02 00 00 00 00 00 00 00\n"
    "B: 00 0b 00 00 00 00 00 00 00\n"
    "B: 03 00 00 00 00 00 80 60 02\n"
    "A: 2f 0 1 0 0 0\n"
    "A: 35 0 100 0 0 0\n"
    "A: 36 0 200 0 0 0\n"
    "A: 39 0 65535 0 0 0\n";  // 17 lines

std::string errorOf(const std::string& text, const std::string& name = "t.evemu") {
  try {
    decodeRecording(text, name, {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(EvdevEvemu, ReadsDescriptionValuesAndEvents) {
  const std::string rec = std::string(kHeader) +
                          "################################\n"
                          "E: 0.000001 0003 0039 0007\t# EV_ABS / ABS_MT_TRACKING_ID   7\n"
                          "E: 0.000001 0003 0035 0050\t# EV_ABS / ABS_MT_POSITION_X    50\n"
                          "E: 0.000001 0003 0036 0100\n"
                          "E: 0.000001 0000 0000 0000\t# ------------ SYN_REPORT (0) ---------- +0ms\n"
                          "\n"
                          "E: 0.020001 0003 0039 -001\n"
                          "E: 0.020001 0000 0000 0000\n";
  EvemuReader reader(rec, "t.evemu");
  const DeviceCaps& c = reader.caps();
  EXPECT_EQ(c.name, "tiny");
  EXPECT_EQ(c.bustype, 0x18);
  EXPECT_TRUE(c.props.test(INPUT_PROP_DIRECT));
  EXPECT_TRUE(c.has(EV_ABS, ABS_MT_SLOT) && c.has(EV_ABS, ABS_MT_TRACKING_ID));
  EXPECT_FALSE(c.has(EV_ABS, ABS_X));
  EXPECT_EQ(c.abs[ABS_MT_POSITION_Y].maximum, 200);
  EXPECT_EQ(c.abs[ABS_MT_SLOT].value, 1);  // the "# Value" comment: the current slot
  RawEvent e;
  ASSERT_TRUE(reader.next(e));
  EXPECT_EQ(reader.line(), 19);
  EXPECT_EQ(e.t_us, 1);
  EXPECT_EQ(e.code, ABS_MT_TRACKING_ID);
  EXPECT_EQ(e.value, 7);
  int n = 1;
  while (reader.next(e)) ++n;
  EXPECT_EQ(n, 6);
  EXPECT_EQ(e.value, 0);
  // The decoder starts in the recorded slot 1.
  EXPECT_EQ(text(decodeRecording(rec, "t.evemu", {}).events), "0 down 1 0.5 0.5\n20 up 1 0.5 0.5\n");
}

TEST(EvdevEvemu, DescribeOutputAndOldFormats) {
  // evemu-describe (no events), 1.1-style A: lines without resolution, no "# EVEMU" line.
  const std::string text =
      "N: old panel\n"
      "I: 0003 0eef 72a1 0210\n"
      "P: 00 00 00 00 00 00 00 00\n"
      "B: 00 0b 00 00 00 00 00 00 00\n"
      "B: 01 00 00 00 00 00 00 00 00\n"
      "B: 01 00 00 00 00 00 00 00 00\n"
      "B: 01 00 00 00 00 00 00 00 00\n"
      "B: 01 00 00 00 00 00 00 00 00\n"
      "B: 01 00 00 00 00 00 00 00 00\n"
      "B: 01 00 04 00 00 00 00 00 00\n"
      "B: 03 03 00 00 00 00 00 00 00\n"
      "A: 00 0 32760 31 0\n"
      "A: 01 0 32760 31 0\n"
      "L: 00 1\n"
      "S: 00 0\r\n";
  const auto r = decodeRecording(text, "d.desc", {});
  EXPECT_TRUE(r.events.empty());
  EXPECT_EQ(r.raw_events, 0);
  EXPECT_EQ(r.protocol, platform::evdev::Protocol::Single);
  EXPECT_TRUE(r.caps.has(EV_KEY, BTN_TOUCH));  // byte 41 of the key mask: code 330
  EXPECT_EQ(r.caps.abs[ABS_X].fuzz, 31);
  EXPECT_EQ(r.caps.vendor, 0x0eef);
}

TEST(EvdevEvemu, WrittenDescriptionReadsBack) {
  DeviceCaps c = panelB(7, 1403, 1871);
  c.abs[ABS_MT_SLOT].value = 4;
  c.abs[ABS_MT_POSITION_X].resolution = 12;
  c.set(EV_KEY, KEY_PAGEDOWN);
  c.set(EV_MSC, MSC_TIMESTAMP);
  c.vendor = 0x2d1f;
  const std::string text = evemuDescription(c);
  EvemuReader reader(text, "w.evemu");
  const DeviceCaps& back = reader.caps();
  EXPECT_EQ(back.name, c.name);
  EXPECT_EQ(back.vendor, c.vendor);
  EXPECT_EQ(back.props, c.props);
  for (unsigned t = 0; t < EV_CNT; ++t) EXPECT_EQ(back.codes[t], c.codes[t]) << "type " << t;
  for (unsigned a = 0; a < ABS_CNT; ++a) {
    EXPECT_EQ(back.abs[a].minimum, c.abs[a].minimum) << a;
    EXPECT_EQ(back.abs[a].maximum, c.abs[a].maximum) << a;
    EXPECT_EQ(back.abs[a].resolution, c.abs[a].resolution) << a;
  }
  EXPECT_EQ(back.abs[ABS_MT_SLOT].value, 4);
}

TEST(EvdevEvemu, TruncatedOrGarbledFilesNameFileAndLine) {
  const std::string h = kHeader;
  const std::string ok = "E: 0.000001 0003 0039 0007\nE: 0.000001 0000 0000 0000\n";
  EXPECT_EQ(errorOf(h + ok), "no error");
  // Cut in the middle of an event line.
  EXPECT_EQ(errorOf(h + ok + "E: 0.010000 0003 00"),
            "t.evemu:20: expected 'E: SEC.USEC TYPE CODE VALUE', got 'E: 0.010000 0003 00'");
  // Cut after a whole line, inside a frame.
  EXPECT_EQ(errorOf(h + ok + "E: 0.010000 0003 0035 0001\n"),
            "t.evemu:20: the recording ends inside a frame: no SYN_REPORT after this event (truncated?)");
  // Cut inside the description: an axis of the B: mask has no A: line.
  EXPECT_EQ(errorOf(h.substr(0, h.find("A: 36"))),
            "t.evemu:15: EV_ABS 0x36 (ABS_MT_POSITION_Y) is in the B: mask but has no A: line (a truncated "
            "description?)");
  const std::string none = "no device description (N: and B: lines): not an evemu recording, or a truncated one";
  EXPECT_EQ(errorOf(""), "t.evemu: " + none);
  EXPECT_EQ(errorOf("# just a comment\n"), "t.evemu:1: " + none);
  EXPECT_EQ(errorOf(ok), "t.evemu:1: " + none);
  EXPECT_EQ(errorOf("N: x\n" + ok), "t.evemu:2: no device description (B: lines): not an evemu recording, or a "
                                     "truncated one");
  EXPECT_EQ(errorOf(h + "E: 0.000001 0003 0039 7 extra\n"),
            "t.evemu:18: expected 'E: SEC.USEC TYPE CODE VALUE', got 'E: 0.000001 0003 0039 7 extra'");
  EXPECT_EQ(errorOf(h + "E: 0.0001 0003 0039 7\n"),
            "t.evemu:18: expected the time as SEC.USEC with 6 digits of microseconds, got '0.0001'");
  EXPECT_EQ(errorOf(h + "E: 0.000001 0003 0039 99999999999\n"),
            "t.evemu:18: expected a 32-bit decimal value, got '99999999999'");
  EXPECT_EQ(errorOf(h + "E: 0.000001 0003 00zz 7\n"),
            "t.evemu:18: expected 'E: SEC.USEC TYPE CODE VALUE', got 'E: 0.000001 0003 00zz 7'");
  EXPECT_EQ(errorOf(h + "E: 0.000001 0030 0000 7\n"), "t.evemu:18: no such event type 0x30");
  EXPECT_EQ(errorOf(h + "E: 0.000001 0003 0040 7\n"), "t.evemu:18: no such EV_ABS code 0x40");
  EXPECT_EQ(errorOf(h + ok + "A: 00 0 10 0 0 0\n"),
            "t.evemu:20: a description line among the events (descriptions come first)");
  EXPECT_EQ(errorOf(h + "\x01\x02garbage\n"), "t.evemu:18: control character U+0001 at column 1");
  EXPECT_EQ(errorOf(h + "hello world\n"),
            "t.evemu:18: expected an evemu line (N:, I:, P:, B:, A:, L:, S: or E:), got 'hello world'");
  EXPECT_EQ(errorOf("N: x\nB: 03 00 00 00 00 00 80\n"),
            "t.evemu:2: expected 'B: TYPE' and 8 hex bytes, got 'B: 03 00 00 00 00 00 80'");
  EXPECT_EQ(errorOf("N: x\nB: 00 0b 00 00 00 00 00 00 00\nA: 00 0 10 0\n"),
            "t.evemu:3: expected 'A: CODE MIN MAX FUZZ FLAT [RESOLUTION]' (code in hex), got 'A: 00 0 10 0'");
  EXPECT_EQ(errorOf("N: x\nB: 00 0b 00 00 00 00 00 00 00\nA: 00 0 10 0 0\nA: 00 0 10 0 0\n"),
            "t.evemu:4: a second A: line for 0x00 (ABS_X) (the first is line 3)");
  EXPECT_EQ(errorOf("N: x\nI: 0003 0000 0000\n"),
            "t.evemu:2: expected 'I: BUS VENDOR PRODUCT VERSION' (4 hex numbers), got 'I: 0003 0000 0000'");
  EXPECT_EQ(errorOf("N: x\nN: y\n"), "t.evemu:2: a second N: line (device name)");
  EXPECT_EQ(errorOf("N: x\nB: 20 00 00 00 00 00 00 00 00\n"), "t.evemu:2: no such event type 0x20");
  EXPECT_EQ(errorOf("N: x\nP: 00 00 00 00 00 00 00 0g\n"), "t.evemu:2: expected a hex byte, got '0g'");
}

}  // namespace
}  // namespace folio::test
