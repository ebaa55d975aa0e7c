// evemu recordings: a strict reader (every malformed line is an error naming file:line) and the
// writer folio-touch synth/record use.
#include "platform/linux/evdev/evemu.h"

#include <cinttypes>
#include <cstdio>
#include <limits>

#include "core/error.h"

namespace folio::platform::evdev {
namespace {

constexpr long long kMaxEvents = 100'000'000;
constexpr int kMaxFields = 12;

// Splits `s` at spaces/tabs into at most kMaxFields fields; returns how many (kMaxFields + 1
// when there are more).
int split(std::string_view s, std::string_view (&f)[kMaxFields]) {
  int n = 0;
  s = ini::trim(s);
  while (!s.empty()) {
    if (n == kMaxFields) return kMaxFields + 1;
    std::size_t end = 0;
    while (end < s.size() && !ini::isSpace(s[end])) ++end;
    f[n++] = s.substr(0, end);
    s = ini::trim(s.substr(end));
  }
  return n;
}

// Up to `digits` hex digits, nothing else.
bool parseHex(std::string_view s, int digits, std::uint32_t& out) {
  if (s.empty() || static_cast<int>(s.size()) > digits) return false;
  std::uint32_t v = 0;
  for (char c : s) {
    int d;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else return false;
    v = v * 16 + static_cast<std::uint32_t>(d);
  }
  out = v;
  return true;
}

// A decimal int32: optional sign, digits (leading zeros allowed, as evemu's "%04d" writes -001).
bool parseInt32(std::string_view s, std::int32_t& out) {
  bool neg = false;
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
    neg = s[0] == '-';
    s.remove_prefix(1);
  }
  if (s.empty() || s.size() > 20) return false;
  long long v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
    if (v > 2147483648LL) return false;
  }
  if (neg) v = -v;
  if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
    return false;
  out = static_cast<std::int32_t>(v);
  return true;
}

bool parseDigits(std::string_view s, int max_digits, long long& out) {
  if (s.empty() || static_cast<int>(s.size()) > max_digits) return false;
  long long v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  out = v;
  return true;
}

std::string hexCode(unsigned code) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%02x", code);
  return buf;
}

std::string codeLabel(unsigned type, unsigned code) {
  std::string s = hexCode(code);
  const char* name = eventCodeName(type, code);
  if (*name) s += std::string(" (") + name + ")";
  return s;
}

// The largest code of each event type evemu writes a mask for (libevdev_event_type_get_max).
int typeMax(unsigned type) {
  switch (type) {
    case EV_SYN: return SYN_MAX;
    case EV_KEY: return KEY_MAX;
    case EV_REL: return REL_MAX;
    case EV_ABS: return ABS_MAX;
    case EV_MSC: return MSC_MAX;
    case EV_SW: return SW_MAX;
    case EV_LED: return LED_MAX;
    case EV_SND: return SND_MAX;
    case EV_REP: return REP_MAX;
    case EV_FF: return FF_MAX;
    default: return -1;
  }
}

// The part of a line before a '#' comment.
std::string_view uncomment(std::string_view s) {
  const std::size_t hash = s.find('#');
  return hash == std::string_view::npos ? s : s.substr(0, hash);
}

// "#   Event type 3 (EV_ABS)" -> 3, "#     Event code 47 (ABS_MT_SLOT)" -> 47, "#       Value 0".
bool commentNumber(std::string_view line, std::string_view key, long long& out) {
  line = ini::trim(line.substr(1));
  if (line.substr(0, key.size()) != key) return false;
  line = ini::trim(line.substr(key.size()));
  bool neg = false;
  if (!line.empty() && line[0] == '-') {
    neg = true;
    line.remove_prefix(1);
  }
  std::size_t end = 0;
  while (end < line.size() && line[end] >= '0' && line[end] <= '9') ++end;
  if (end == 0 || end > 10) return false;
  const std::string_view rest = ini::trim(line.substr(end));
  if (!rest.empty() && rest[0] != '(') return false;
  long long v = 0;
  parseDigits(line.substr(0, end), 10, v);
  out = neg ? -v : v;
  return true;
}

}  // namespace

EvemuReader::EvemuReader(std::string_view text, std::string source)
    : lines_(text, source), source_(std::move(source)) {
  parseDescription();
}

void EvemuReader::fail(const std::string& what) const { throw InputError(source_, current_line_, what); }

bool EvemuReader::fetch(std::string_view& line) {
  while (lines_.next(line)) {
    current_line_ = lines_.lineNumber();
    const std::string_view t = ini::trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      long long v = 0;
      if (commentNumber(t, "Event type", v)) {
        comment_type_ = static_cast<int>(v);
        comment_code_ = -1;
      } else if (commentNumber(t, "Event code", v)) {
        comment_code_ = static_cast<int>(v);
      } else if (comment_type_ == EV_ABS && comment_code_ >= 0 && comment_code_ < ABS_CNT &&
                 commentNumber(t, "Value", v) && v >= std::numeric_limits<std::int32_t>::min() &&
                 v <= std::numeric_limits<std::int32_t>::max()) {
        caps_.abs[comment_code_].value = static_cast<std::int32_t>(v);
      }
      continue;
    }
    line = t;
    return true;
  }
  return false;
}

void EvemuReader::parseDescription() {
  std::bitset<ABS_CNT> abs_lines;
  int abs_line_of[ABS_CNT] = {};
  int mask_bytes[EV_CNT] = {};
  int prop_bytes = 0;
  bool have_name = false, have_id = false, have_mask = false;
  std::string_view line;
  while (fetch(line)) {
    if (line.size() < 2 || line[1] != ':') {
      fail("expected an evemu line (N:, I:, P:, B:, A:, L:, S: or E:), got " + ini::quote(line));
    }
    const char kind = line[0];
    if (kind == 'E') {
      pending_ = line;
      pending_line_ = current_line_;
      has_pending_ = true;
      break;
    }
    if (kind == 'N') {
      if (have_name) fail("a second N: line (device name)");
      caps_.name = std::string(ini::trim(line.substr(2)));
      have_name = true;
      continue;
    }
    std::string_view f[kMaxFields];
    const int n = split(uncomment(line.substr(2)), f);
    switch (kind) {
      case 'I': {
        std::uint32_t v[4];
        if (n != 4 || !parseHex(f[0], 4, v[0]) || !parseHex(f[1], 4, v[1]) || !parseHex(f[2], 4, v[2]) ||
            !parseHex(f[3], 4, v[3]))
          fail("expected 'I: BUS VENDOR PRODUCT VERSION' (4 hex numbers), got " + ini::quote(line));
        if (have_id) fail("a second I: line");
        caps_.bustype = static_cast<std::uint16_t>(v[0]);
        caps_.vendor = static_cast<std::uint16_t>(v[1]);
        caps_.product = static_cast<std::uint16_t>(v[2]);
        caps_.version = static_cast<std::uint16_t>(v[3]);
        have_id = true;
        break;
      }
      case 'P': {
        if (n != 8) fail("expected 'P:' and 8 hex bytes, got " + ini::quote(line));
        for (int i = 0; i < 8; ++i) {
          std::uint32_t b = 0;
          if (!parseHex(f[i], 2, b)) fail("expected a hex byte, got " + ini::quote(f[i]));
          for (int bit = 0; bit < 8; ++bit) {
            const int code = (prop_bytes + i) * 8 + bit;
            if ((b >> bit & 1u) && code < INPUT_PROP_CNT) caps_.props.set(static_cast<std::size_t>(code));
          }
        }
        prop_bytes += 8;
        break;
      }
      case 'B': {
        std::uint32_t type = 0;
        if (n != 9 || !parseHex(f[0], 2, type))
          fail("expected 'B: TYPE' and 8 hex bytes, got " + ini::quote(line));
        if (type >= EV_CNT) fail("no such event type " + hexCode(type));
        for (int i = 0; i < 8; ++i) {
          std::uint32_t b = 0;
          if (!parseHex(f[1 + i], 2, b)) fail("expected a hex byte, got " + ini::quote(f[1 + i]));
          for (int bit = 0; bit < 8; ++bit) {
            const int code = (mask_bytes[type] + i) * 8 + bit;
            if (b >> bit & 1u) caps_.set(type, static_cast<unsigned>(code));
          }
        }
        if (mask_bytes[type] < 4 * KEY_CNT) mask_bytes[type] += 8;
        have_mask = true;
        break;
      }
      case 'A': {
        std::uint32_t code = 0;
        std::int32_t v[5] = {};
        bool ok = (n == 5 || n == 6) && parseHex(f[0], 2, code);
        for (int i = 1; ok && i < n; ++i) ok = parseInt32(f[i], v[i - 1]);
        if (!ok)
          fail("expected 'A: CODE MIN MAX FUZZ FLAT [RESOLUTION]' (code in hex), got " + ini::quote(line));
        if (code >= ABS_CNT) fail("no such EV_ABS code " + hexCode(code));
        if (abs_lines.test(code))
          fail("a second A: line for " + codeLabel(EV_ABS, code) + " (the first is line " +
               std::to_string(abs_line_of[code]) + ")");
        abs_lines.set(code);
        abs_line_of[code] = current_line_;
        AbsInfo& a = caps_.abs[code];
        a.minimum = v[0];
        a.maximum = v[1];
        a.fuzz = v[2];
        a.flat = v[3];
        a.resolution = v[4];
        caps_.set(EV_ABS, code);
        break;
      }
      case 'L':
      case 'S': {
        std::uint32_t code = 0;
        std::int32_t state = 0;
        if (n != 2 || !parseHex(f[0], 2, code) || !parseInt32(f[1], state))
          fail(std::string("expected '") + kind + ": CODE STATE', got " + ini::quote(line));
        break;
      }
      default:
        fail("expected an evemu line (N:, I:, P:, B:, A:, L:, S: or E:), got " + ini::quote(line));
    }
  }
  if (!has_pending_) current_line_ = lines_.lineNumber();
  if (!have_name || !have_mask) {
    fail(std::string("no device description (") + (have_name ? "" : "N: ") +
         (have_name || have_mask ? "" : "and ") + (have_mask ? "" : "B: ") +
         "lines): not an evemu recording, or a truncated one");
  }
  for (unsigned code = 0; code < ABS_CNT; ++code) {
    if (caps_.has(EV_ABS, code) && !abs_lines.test(code))
      fail("EV_ABS " + codeLabel(EV_ABS, code) +
           " is in the B: mask but has no A: line (a truncated description?)");
  }
}

void EvemuReader::parseEvent(std::string_view line, RawEvent& e) {
  std::string_view f[kMaxFields];
  const int n = split(uncomment(line.substr(2)), f);
  const auto bad = [&] { fail("expected 'E: SEC.USEC TYPE CODE VALUE', got " + ini::quote(line)); };
  if (n != 4) bad();
  const std::size_t dot = f[0].find('.');
  long long sec = 0, usec = 0;
  if (dot == std::string_view::npos || !parseDigits(f[0].substr(0, dot), 12, sec) ||
      f[0].size() - dot - 1 != 6 || !parseDigits(f[0].substr(dot + 1), 6, usec))
    fail("expected the time as SEC.USEC with 6 digits of microseconds, got " + ini::quote(f[0]));
  std::uint32_t type = 0, code = 0;
  if (!parseHex(f[1], 4, type) || !parseHex(f[2], 4, code)) bad();
  if (!parseInt32(f[3], e.value)) fail("expected a 32-bit decimal value, got " + ini::quote(f[3]));
  if (type >= EV_CNT) fail("no such event type " + hexCode(type));
  const int max = typeMax(type);
  if (static_cast<int>(code) > (max < 0 ? KEY_MAX : max))
    fail(std::string("no such ") + (*eventTypeName(type) ? eventTypeName(type) : "event") + " code " +
         hexCode(code));
  e.t_us = sec * 1'000'000 + usec;
  e.type = static_cast<std::uint16_t>(type);
  e.code = static_cast<std::uint16_t>(code);
}

bool EvemuReader::next(RawEvent& e) {
  std::string_view line;
  if (has_pending_) {
    line = pending_;
    current_line_ = pending_line_;
    has_pending_ = false;
  } else if (!fetch(line)) {
    if (!last_was_report_) {
      current_line_ = last_event_line_;
      fail("the recording ends inside a frame: no SYN_REPORT after this event (truncated?)");
    }
    return false;
  }
  if (line.size() < 2 || line[0] != 'E' || line[1] != ':') {
    if (line.size() >= 2 && line[1] == ':' && std::string_view("NIPBALS").find(line[0]) != std::string_view::npos)
      fail("a description line among the events (descriptions come first)");
    fail("expected an event 'E: SEC.USEC TYPE CODE VALUE', got " + ini::quote(line));
  }
  if (++events_ > kMaxEvents) fail("more than " + std::to_string(kMaxEvents) + " events");
  parseEvent(line, e);
  event_line_ = current_line_;
  last_event_line_ = current_line_;
  last_was_report_ = e.type == EV_SYN && e.code == SYN_REPORT;
  return true;
}

DeviceCaps readEvemuDescription(const std::string& path) {
  const std::string text = ini::readTextFile(path);
  EvemuReader reader(text, path);
  return reader.caps();
}

std::string evemuDescription(const DeviceCaps& c) {
  std::string out;
  char buf[160];
  std::string name;
  for (char ch : c.name) name += (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ? '?' : ch;
  out += "# EVEMU 1.3\n";
  out += "# Input device name: \"" + name + "\"\n";
  std::snprintf(buf, sizeof buf, "# Input device ID: bus %#04x vendor %#04x product %#04x version %#04x\n",
                c.bustype, c.vendor, c.product, c.version);
  out += buf;
  out += "# Supported events:\n";
  for (unsigned type = 0; type < EV_CNT; ++type) {
    if (!c.hasType(type)) continue;
    std::snprintf(buf, sizeof buf, "#   Event type %u (%s)\n", type, eventTypeName(type));
    out += buf;
    if (type != EV_ABS) continue;
    for (unsigned code = 0; code < ABS_CNT; ++code) {
      if (!c.has(EV_ABS, code)) continue;
      const AbsInfo& a = c.abs[code];
      std::snprintf(buf, sizeof buf,
                    "#     Event code %u (%s)\n#       Value   %6d\n#       Min     %6d\n"
                    "#       Max     %6d\n",
                    code, eventCodeName(EV_ABS, code), a.value, a.minimum, a.maximum);
      out += buf;
    }
  }
  out += "N: " + (name.empty() ? std::string("unnamed") : name) + "\n";
  std::snprintf(buf, sizeof buf, "I: %04x %04x %04x %04x\n", c.bustype, c.vendor, c.product, c.version);
  out += buf;
  for (int byte = 0; byte < (INPUT_PROP_CNT + 7) / 8; byte += 8) {
    out += "P:";
    for (int i = 0; i < 8; ++i) {
      unsigned v = 0;
      for (int bit = 0; bit < 8; ++bit) {
        const int p = (byte + i) * 8 + bit;
        if (p < INPUT_PROP_CNT && c.props.test(static_cast<std::size_t>(p))) v |= 1u << bit;
      }
      std::snprintf(buf, sizeof buf, " %02x", v);
      out += buf;
    }
    out += "\n";
  }
  for (unsigned type = 0; type < EV_CNT; ++type) {
    const int max = typeMax(type);
    if (max < 0) continue;
    const int bytes = (max + 1 + 7) / 8;
    for (int byte = 0; byte < bytes; byte += 8) {
      std::snprintf(buf, sizeof buf, "B: %02x", type);
      out += buf;
      for (int i = 0; i < 8; ++i) {
        unsigned v = 0;
        for (int bit = 0; bit < 8; ++bit) {
          const unsigned code = static_cast<unsigned>((byte + i) * 8 + bit);
          const bool on = type == EV_SYN && !c.hasType(EV_SYN)
                              ? (code == SYN_REPORT || code == SYN_CONFIG || code == SYN_DROPPED)
                              : c.has(type, code);
          if (on) v |= 1u << bit;
        }
        std::snprintf(buf, sizeof buf, " %02x", v);
        out += buf;
      }
      out += "\n";
    }
  }
  for (unsigned code = 0; code < ABS_CNT; ++code) {
    if (!c.has(EV_ABS, code)) continue;
    const AbsInfo& a = c.abs[code];
    std::snprintf(buf, sizeof buf, "A: %02x %d %d %d %d %d\n", code, a.minimum, a.maximum, a.fuzz, a.flat,
                  a.resolution);
    out += buf;
  }
  return out;
}

void appendEvemuEvent(std::string& out, const RawEvent& e) {
  char buf[160];
  const long long t = e.t_us < 0 ? 0 : e.t_us;
  int n = std::snprintf(buf, sizeof buf, "E: %lld.%06lld %04x %04x %04d\t", t / 1'000'000, t % 1'000'000,
                        e.type, e.code, e.value);
  const char* name = eventCodeName(e.type, e.code);
  if (e.type == EV_SYN) {
    std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "# ------------ %s (%d) ----------\n",
                  *name ? name : "EV_SYN", e.value);
  } else {
    std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "# %s / %-20s %d\n", eventTypeName(e.type),
                  *name ? name : "?", e.value);
  }
  out += buf;
}

}  // namespace folio::platform::evdev
