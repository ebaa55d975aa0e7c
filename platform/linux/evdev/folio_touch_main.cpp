// folio-touch: evemu recordings and touch devices, through folio's own evdev decoder.
//   decode FILE     a recording -> the contacts as a gesture script
//   synth GESTURE   a gesture script -> a recording of a panel (the inverse, for tests)
//   record          a live device -> an evemu recording (so users can send theirs)
#include <signal.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/ini.h"
#include "platform/linux/evdev/evdev_device.h"
#include "platform/linux/evdev/evdev_sys.h"
#include "platform/linux/evdev/evemu.h"
#include "platform/linux/evdev/recording.h"
#include "platform/linux/evdev/synth.h"
#include "platform/linux/evdev/touch_script.h"
#include "tools/tool_main.h"

namespace {

using namespace folio;
using namespace folio::platform::evdev;
using folio::platform::PanelTransform;

constexpr const char* kTool = "folio-touch";

constexpr const char* kUsage =
    "usage: folio-touch decode FILE [--swap-xy] [--invert-x] [--invert-y]\n"
    "       folio-touch synth GESTURE (--panel FILE | --range XMAXxYMAX) [--protocol a|b|single]\n"
    "                   [--swap-xy] [--invert-x] [--invert-y]\n"
    "       folio-touch record [--device PATH]\n"
    "decode prints an evemu recording's contacts as a gesture script (T_MS down|move|up SLOT X Y,\n"
    "plus 'T_MS cancel SLOT X Y' and 'T_MS key forward|back'); synth writes the recording of a\n"
    "panel that decodes to GESTURE; record writes an evemu recording of a live device until\n"
    "Ctrl-C. Bad input: one line naming file:line, exit 2.\n";

bool transformOption(const std::string& a, PanelTransform& t) {
  if (a == "--swap-xy") t.swap_xy = true;
  else if (a == "--invert-x") t.invert_x = true;
  else if (a == "--invert-y") t.invert_y = true;
  else return false;
  return true;
}

int decode(const std::vector<std::string>& args) {
  std::string file;
  PanelTransform t;
  for (const std::string& a : args) {
    if (transformOption(a, t)) continue;
    if (a.starts_with("--")) tools::usageError(kTool, "decode: unknown option " + a);
    if (!file.empty()) tools::usageError(kTool, "decode takes one FILE");
    file = a;
  }
  if (file.empty()) tools::usageError(kTool, "decode: no FILE");
  const std::string text = ini::readTextFile(file);
  const DecodedRecording r = decodeRecording(text, file, t);
  const bool mt = r.protocol == Protocol::MultitouchA || r.protocol == Protocol::MultitouchB;
  const AbsInfo& x = r.caps.abs[mt ? ABS_MT_POSITION_X : ABS_X];
  const AbsInfo& y = r.caps.abs[mt ? ABS_MT_POSITION_Y : ABS_Y];
  int contacts = 0, keys = 0, cancels = 0;
  for (const input::TouchEvent& e : r.events) {
    contacts += e.kind == input::TouchKind::Down;
    keys += e.kind == input::TouchKind::KeyForward || e.kind == input::TouchKind::KeyBack;
    cancels += e.kind == input::TouchKind::Cancel;
  }
  std::string out = "# folio-touch decode " + file + "\n# device \"" + r.caps.name + "\", protocol " +
                    protocolName(r.protocol);
  if (r.protocol != Protocol::None)
    out += ", x " + std::to_string(x.minimum) + ".." + std::to_string(x.maximum) + ", y " +
           std::to_string(y.minimum) + ".." + std::to_string(y.maximum);
  if (r.protocol == Protocol::MultitouchB)
    out += ", " + std::to_string(std::min(r.caps.abs[ABS_MT_SLOT].maximum + 1, kMaxDeviceSlots)) + " slots";
  out += "\n# " + std::to_string(r.raw_events) + " raw events: " + std::to_string(contacts) + " contacts, " +
         std::to_string(cancels) + " cancelled, " + std::to_string(keys) + " page keys";
  if (r.dropped_sections > 0)
    out += ", " + std::to_string(r.dropped_sections) + " SYN_DROPPED (not resynced: a recording has no state)";
  out += "\n";
  for (const input::TouchEvent& e : r.events) out += formatTouchEvent(e);
  std::fwrite(out.data(), 1, out.size(), stdout);
  return 0;
}

int synth(const std::vector<std::string>& args) {
  std::string gesture, panel, range, protocol;
  PanelTransform t;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (transformOption(a, t)) continue;
    const auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) tools::usageError(kTool, "synth: " + a + " needs a value");
      return args[++i];
    };
    if (a == "--panel") panel = value();
    else if (a == "--range") range = value();
    else if (a == "--protocol") protocol = value();
    else if (a.starts_with("--")) tools::usageError(kTool, "synth: unknown option " + a);
    else if (!gesture.empty()) tools::usageError(kTool, "synth takes one GESTURE file");
    else gesture = a;
  }
  if (gesture.empty()) tools::usageError(kTool, "synth: no GESTURE file");
  if (panel.empty() == range.empty()) tools::usageError(kTool, "synth: give one of --panel FILE and --range XMAXxYMAX");
  Protocol p = Protocol::None;
  if (protocol == "a") p = Protocol::MultitouchA;
  else if (protocol == "b") p = Protocol::MultitouchB;
  else if (protocol == "single") p = Protocol::Single;
  else if (!protocol.empty()) tools::usageError(kTool, "synth: --protocol must be a, b or single, got '" + protocol + "'");

  DeviceCaps caps;
  if (!range.empty()) {
    const std::size_t xpos = range.find('x');
    if (xpos == std::string::npos) tools::usageError(kTool, "synth: --range must be XMAXxYMAX, got '" + range + "'");
    const int xmax = tools::integerArg(kTool, "--range", range.substr(0, xpos), 1, 1 << 30);
    const int ymax = tools::integerArg(kTool, "--range", range.substr(xpos + 1), 1, 1 << 30);
    if (p == Protocol::None) p = Protocol::MultitouchB;
    caps = rangePanel(xmax, ymax, p);
  } else {
    caps = readEvemuDescription(panel);
    if (p == Protocol::None) p = protocolOf(caps);
    if (p == Protocol::None) throw InputError(panel, 0, "the panel has no touch axes");
    const std::string problem = protocolProblem(caps, p);
    if (!problem.empty()) throw InputError(panel, 0, problem);
  }
  const std::vector<ScriptEvent> events = parseTouchScript(ini::readTextFile(gesture), gesture);
  const std::string out = synthesize(caps, p, t, events, gesture);
  std::fwrite(out.data(), 1, out.size(), stdout);
  return 0;
}

volatile sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

int record(const std::vector<std::string>& args) {
  std::string device;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--device" && i + 1 < args.size()) device = args[++i];
    else tools::usageError(kTool, "record: unknown argument " + args[i]);
  }
  EvdevSys& sys = linuxEvdevSys();
  if (device.empty()) {
    std::string keys_only;
    for (const std::string& path : listEventDevices(sys, "/dev/input")) {
      const int fd = sys.open(path);
      if (fd < 0) continue;
      DeviceCaps c;
      const bool ok = queryCaps(sys, fd, c) >= 0;
      sys.close(fd);
      if (!ok || isIndirectOrSensor(c)) continue;
      if (protocolOf(c) != Protocol::None) {
        device = path;
        break;
      }
      if (keys_only.empty() && hasPageKeys(c)) keys_only = path;
    }
    if (device.empty()) device = keys_only;
    if (device.empty())
      throw InputError("/dev/input", 0, "no touch device or page keys found (or no permission: try the input group)");
  }
  const int fd = sys.open(device);
  if (fd < 0) throw InputError(device, 0, std::string("cannot open: ") + std::strerror(-fd));
  DeviceCaps caps;
  const int r = queryCaps(sys, fd, caps);
  if (r < 0) throw InputError(device, 0, std::string("not an evdev device: ") + std::strerror(-r));

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);  // no SA_RESTART: poll returns EINTR
  sigaction(SIGTERM, &sa, nullptr);
  std::fprintf(stderr, "%s: recording %s \"%s\" (protocol %s); Ctrl-C ends\n", kTool, device.c_str(),
               caps.name.c_str(), protocolName(protocolOf(caps)));
  const int end = recordDevice(
      sys, fd, device, [] { return g_stop != 0; },
      [](const std::string& piece) {
        std::fwrite(piece.data(), 1, piece.size(), stdout);
        std::fflush(stdout);
      });
  int status = 0;
  if (end < 0) {
    std::fprintf(stderr, "%s: %s: %s; recording ends\n", kTool, device.c_str(), std::strerror(-end));
    status = 1;
  }
  sys.close(fd);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  return tools::runTool(kTool, [&] {
    if (command == "decode") return decode(args);
    if (command == "synth") return synth(args);
    if (command == "record") return record(args);
    tools::usageError(kTool, "unknown command '" + command + "' (decode, synth or record)");
  });
}
