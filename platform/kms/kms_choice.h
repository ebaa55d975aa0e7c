#pragma once
// Choosing what to drive: the card (given, or the first with a connected connector), the connector
// (by name, or the first connected), the mode (WxH[@R], or the preferred one), a CRTC the connector's
// encoders can reach, and that CRTC's primary plane with the atomic properties we set.
// Every failure is a KmsError with one line naming the card, connector or mode.
#include <cstdint>
#include <memory>
#include <string>

#include "kms/drm_device.h"
#include "kms/kms_display.h"

namespace folio::platform::kms {

// Property ids of the objects an atomic commit touches (0: the object lacks it).
struct AtomicProps {
  std::uint32_t connector_crtc_id = 0;
  std::uint32_t crtc_mode_id = 0, crtc_active = 0;
  std::uint32_t plane_fb_id = 0, plane_crtc_id = 0, plane_src_x = 0, plane_src_y = 0, plane_src_w = 0,
                plane_src_h = 0, plane_crtc_x = 0, plane_crtc_y = 0, plane_crtc_w = 0, plane_crtc_h = 0;
  std::uint32_t plane_damage_clips = 0;  // FB_DAMAGE_CLIPS: optional
  bool complete() const;  // everything but the damage clips is there
};

struct Selection {
  std::unique_ptr<DrmDevice> device;
  ConnectorInfo connector;
  drmModeModeInfo mode{};
  std::uint32_t crtc_id = 0;
  int crtc_index = 0;
  std::uint32_t plane_id = 0;  // primary plane (atomic only)
  bool atomic = false;         // the device accepted the atomic cap and has what a commit needs
  AtomicProps props;
};

Selection choose(DrmSystem& system, const KmsOptions& options);

// Every card with its connectors (connected or not) and their modes, one line each, for a --list
// option; cards that cannot be opened say why. Changes nothing on the display.
std::string describeCards(DrmSystem& system);

// "1404x1872@85" (vrefresh, or computed from the clock when the driver leaves it 0).
std::string modeName(const drmModeModeInfo& mode);
int modeRefreshHz(const drmModeModeInfo& mode);

}  // namespace folio::platform::kms
