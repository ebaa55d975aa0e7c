// Mode set, flips with damage clips, and the restore path (kms_output.h).
#include "kms/kms_output.h"

#include <cerrno>
#include <chrono>
#include <cstring>

#include <xf86drm.h>

namespace folio::platform::kms {
namespace {

std::string errnoText(int negative_errno) { return std::strerror(-negative_errno); }

}  // namespace

KmsOutput::KmsOutput(Selection& sel, int flip_timeout_ms)
    : dev_(*sel.device), sel_(sel), flip_timeout_ms_(flip_timeout_ms), atomic_(sel.atomic) {
  // What the CRTC shows now, and which connectors it drives (through their current encoders).
  dev_.crtc(sel.crtc_id, &saved_.crtc);
  Resources res;
  if (dev_.resources(&res)) {
    for (std::uint32_t id : res.connectors) {
      ConnectorInfo c;
      EncoderInfo e;
      if (dev_.connector(id, &c) && c.encoder_id && dev_.encoder(c.encoder_id, &e) && e.crtc_id == sel.crtc_id)
        saved_.connectors.push_back(id);
    }
  }
}

KmsOutput::~KmsOutput() {
  std::string ignored;
  restore(&ignored);
}

void KmsOutput::addPlane(std::uint32_t fb_id) {
  const AtomicProps& p = sel_.props;
  const std::uint32_t w = sel_.mode.hdisplay, h = sel_.mode.vdisplay;
  const std::uint32_t plane = sel_.plane_id;
  const AtomicItem plane_items[] = {
      {plane, p.plane_fb_id, fb_id},     {plane, p.plane_crtc_id, sel_.crtc_id},
      {plane, p.plane_src_x, 0},         {plane, p.plane_src_y, 0},
      {plane, p.plane_src_w, std::uint64_t{w} << 16}, {plane, p.plane_src_h, std::uint64_t{h} << 16},
      {plane, p.plane_crtc_x, 0},        {plane, p.plane_crtc_y, 0},
      {plane, p.plane_crtc_w, w},        {plane, p.plane_crtc_h, h},
  };
  for (const AtomicItem& it : plane_items) items_[item_count_++] = it;
}

bool KmsOutput::modesetAtomic(std::uint32_t fb_id, std::string* error) {
  if (!mode_blob_ && dev_.createBlob(&sel_.mode, sizeof sel_.mode, &mode_blob_) != 0) {
    *error = "cannot create the mode blob";
    return false;
  }
  item_count_ = 0;
  items_[item_count_++] = {sel_.connector.id, sel_.props.connector_crtc_id, sel_.crtc_id};
  items_[item_count_++] = {sel_.crtc_id, sel_.props.crtc_mode_id, mode_blob_};
  items_[item_count_++] = {sel_.crtc_id, sel_.props.crtc_active, 1};
  addPlane(fb_id);
  if (sel_.props.plane_damage_clips) items_[item_count_++] = {sel_.plane_id, sel_.props.plane_damage_clips, 0};
  const int ret = dev_.atomicCommit(items_.data(), item_count_, DRM_MODE_ATOMIC_ALLOW_MODESET);
  if (ret != 0) {
    *error = "atomic mode set refused: " + errnoText(ret);
    return false;
  }
  return true;
}

bool KmsOutput::modesetLegacy(std::uint32_t fb_id, std::string* error) {
  const int ret = dev_.setCrtc(sel_.crtc_id, fb_id, 0, 0, &sel_.connector.id, 1, &sel_.mode);
  if (ret != 0) {
    *error = dev_.path() + ": cannot set mode " + modeName(sel_.mode) + " on " + sel_.connector.name + ": " +
             errnoText(ret) + (ret == -EACCES ? " (another program, e.g. a compositor, is the DRM master)" : "");
    return false;
  }
  return true;
}

bool KmsOutput::waitPendingFlip(std::string* error) {
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::milliseconds(flip_timeout_ms_);
  while (flip_pending_) {
    const int left =
        static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now()).count());
    if (left <= 0) {
      *error = dev_.path() + ": page flip did not complete within " + std::to_string(flip_timeout_ms_) + " ms";
      return false;
    }
    const int ret = dev_.waitFlip(left);
    if (ret == 1) flip_pending_ = false;
    else if (ret < 0 && ret != -EINTR) {  // a signal: keep waiting, the flip still comes
      *error = dev_.path() + ": waiting for a page flip: " + errnoText(ret);
      return false;
    }
  }
  return true;
}

bool KmsOutput::flip(std::uint32_t fb_id, const Rect* damage, std::string* error) {
  if (atomic_) {
    item_count_ = 0;
    addPlane(fb_id);
    std::uint32_t clip_blob = 0;
    if (sel_.props.plane_damage_clips) {
      if (damage) {
        const Rect r = damage->intersected({0, 0, sel_.mode.hdisplay, sel_.mode.vdisplay});
        const drm_mode_rect clip{r.x, r.y, r.right(), r.bottom()};
        if (!r.empty() && dev_.createBlob(&clip, sizeof clip, &clip_blob) != 0) clip_blob = 0;
      }
      items_[item_count_++] = {sel_.plane_id, sel_.props.plane_damage_clips, clip_blob};
    }
    const int ret =
        dev_.atomicCommit(items_.data(), item_count_, DRM_MODE_ATOMIC_NONBLOCK | DRM_MODE_PAGE_FLIP_EVENT);
    if (clip_blob) dev_.destroyBlob(clip_blob);  // the commit holds its own reference
    if (ret != 0) {
      *error = dev_.path() + ": atomic page flip refused: " + errnoText(ret);
      return false;
    }
  } else {
    const int ret = dev_.pageFlip(sel_.crtc_id, fb_id, DRM_MODE_PAGE_FLIP_EVENT);
    if (ret != 0) {
      *error = dev_.path() + ": page flip refused: " + errnoText(ret);
      return false;
    }
  }
  flip_pending_ = true;
  return waitPendingFlip(error);
}

bool KmsOutput::show(std::uint32_t fb_id, const Rect* damage, std::string* error) {
  if (restored_) {
    *error = "display already restored";
    return false;
  }
  if (!waitPendingFlip(error)) return false;
  if (mode_set_) return flip(fb_id, damage, error);
  if (atomic_) {
    std::string atomic_error;
    if (modesetAtomic(fb_id, &atomic_error)) {
      mode_set_ = true;
      return true;
    }
    atomic_ = false;  // the driver refused atomic: legacy modesetting from now on
  }
  mode_set_ = modesetLegacy(fb_id, error);
  return mode_set_;
}

bool KmsOutput::restore(std::string* error) {
  if (restored_) return true;
  restored_ = true;
  bool ok = true;
  std::string wait_error;
  if (!waitPendingFlip(&wait_error)) flip_pending_ = false;  // restore anyway; setCrtc may still work
  if (mode_set_) {
    const CrtcInfo& c = saved_.crtc;
    int ret;
    if (c.mode_valid && c.fb_id)
      ret = dev_.setCrtc(c.id, c.fb_id, c.x, c.y, saved_.connectors.data(),
                         static_cast<int>(saved_.connectors.size()), &c.mode);
    else
      ret = dev_.setCrtc(sel_.crtc_id, 0, 0, 0, nullptr, 0, nullptr);  // it was off: switch it off
    if (ret != 0) {
      *error = dev_.path() + ": cannot restore the previous mode on " + sel_.connector.name + ": " + errnoText(ret);
      ok = false;
    }
  }
  if (mode_blob_) dev_.destroyBlob(mode_blob_);
  mode_blob_ = 0;
  return ok;
}

}  // namespace folio::platform::kms
