#pragma once
// The live devices behind DeviceTouchSource, over the EvdevSys interface (the real kernel or a
// test's fake): discovery, hot-plug through inotify, batched non-blocking reads, the decoder,
// SYN_DROPPED resync, ENODEV and reopen, CLOCK_MONOTONIC timestamps.
//
// - Discovery: every <dir>/event* that has touch axes or page keys (protocolOf / hasPageKeys),
//   except touchpads and accelerometers (isIndirectOrSensor), in event-number order; or only
//   the one path given (then any touch or page-key device, and an error if it is neither).
// - inotify on the directory (IN_CREATE, IN_ATTRIB, IN_MOVED_TO): a node that appears, or whose
//   permissions change (udev, logind ACLs), is tried again; that is also how a device that went
//   away (ENODEV: unplugged, revoked, or re-registered after resume) comes back. Nothing is
//   polled on a timer.
// - On open: EVIOCSCLOCKID(CLOCK_MONOTONIC); when refused (a warning), the device's
//   CLOCK_REALTIME stamps are moved onto CLOCK_MONOTONIC with the clocks' current offset. Every
//   stamp is clamped to "now" and to never go backwards. Then the state is read (EVIOCGKEY,
//   EVIOCGABS, EVIOCGMTSLOTS): fingers already down are Downs.
// - SYN_DROPPED: the decoder discards to the next SYN_REPORT; then what the kernel still queues
//   is read and dropped (it is older than the state about to be read), the state is re-read and
//   the decoder emits the difference.
// - ENODEV or any other read error: every contact of the device is Cancelled, the fd closed,
//   and the device waits for inotify to bring it back.
// - Several touch devices: their contacts share the output slots 0..9 (a device's own slot
//   number when free).
#include <memory>
#include <string>
#include <vector>

#include "platform/linux/evdev/evdev_sys.h"
#include "platform/linux/evdev/touch_input.h"

namespace folio::platform::evdev {

// `dir` is where discovery looks (/dev/input); ignored when touch_path is given (its own
// directory is watched then).
std::unique_ptr<DeviceTouchSource> openDeviceTouchSource(EvdevSys& sys, const std::string& touch_path,
                                                         const PanelTransform& transform,
                                                         DeviceTouchSource::Warn warn,
                                                         const std::string& dir = "/dev/input");

// <dir>/event* in event-number order (event2 before event10).
std::vector<std::string> listEventDevices(EvdevSys& sys, const std::string& dir);

}  // namespace folio::platform::evdev
