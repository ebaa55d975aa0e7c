#pragma once
// folio-touch synth: touch events -> an evemu recording of a panel, the inverse of decode
// (decode(synth(G)) gives G back within one axis unit, for the protocols' limits below).
//
// - Frames: events with the same T_MS share a frame as long as they come in the order the
//   decoder emits them (Up/Cancel, Move, Down, each by slot) and, for protocol A and single
//   touch, name a slot once; otherwise a new frame starts at the same time. A recording whose
//   first event is after 0 starts with an empty SYN_REPORT at 0, so T_MS survives the round trip.
// - Protocol B writes what the kernel would: ABS_MT_SLOT when the slot changes, a new
//   ABS_MT_TRACKING_ID per contact, -1 on lift, only the axes that changed, and the pointer
//   emulation (BTN_TOUCH, ABS_X/ABS_Y of the lowest slot down) when the panel has it. cancel
//   turns the contact into a palm (ABS_MT_TOOL_TYPE MT_TOOL_PALM), then ends it.
// - Protocol A writes the whole contact set every frame (with ABS_MT_TRACKING_ID = the slot when
//   the panel has it; without it the decoder follows contacts by position, so slots come back
//   only as the lowest free ones) and an empty SYN_MT_REPORT frame when the last contact lifts.
// - Single touch: ABS_X/ABS_Y with BTN_TOUCH (or BTN_LEFT, or ABS_PRESSURE); one contact at a
//   time, decoded as slot 0.
// - key forward|back: a press and a release of KEY_PAGEDOWN/KEY_NEXT/KEY_NEXTSONG (back:
//   KEY_PAGEUP/...), whichever the panel has.
// - Moves that change no raw axis value vanish (the kernel sends nothing for them either).
#include <string>
#include <vector>

#include "platform/linux/evdev/evdev_types.h"
#include "platform/linux/evdev/touch_input.h"
#include "platform/linux/evdev/touch_script.h"

namespace folio::platform::evdev {

// The panel `--range XMAXxYMAX --protocol P` describes: axes 0..XMAX and 0..YMAX, 10 slots,
// tracking ids, tool type (for cancel), pointer emulation, INPUT_PROP_DIRECT, page keys.
DeviceCaps rangePanel(int xmax, int ymax, Protocol protocol);

// "" when `caps` can carry `protocol`, else why not.
std::string protocolProblem(const DeviceCaps& caps, Protocol protocol);

// The recording (description + events). Throws folio::InputError(source, line, ...) for an
// event the panel cannot express (a slot beyond its slots, two contacts on a single-touch
// panel, cancel without ABS_MT_TOOL_TYPE, a key it does not have).
std::string synthesize(const DeviceCaps& caps, Protocol protocol, const PanelTransform& transform,
                       const std::vector<ScriptEvent>& events, const std::string& source);

}  // namespace folio::platform::evdev
