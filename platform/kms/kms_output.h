#pragma once
// Showing framebuffers on the chosen CRTC: the first frame sets the mode (atomic with ALLOW_MODESET,
// else legacy drmModeSetCrtc), later frames flip on vblank (atomic NONBLOCK | PAGE_FLIP_EVENT with
// FB_DAMAGE_CLIPS = the damage rectangle, or drmModePageFlip) and wait for the flip event. The CRTC's
// state before we touched it (mode, framebuffer, position, connectors) is saved at construction and
// put back by restore() (also run by the destructor).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/rect.h"
#include "kms/kms_choice.h"

namespace folio::platform::kms {

struct SavedCrtc {
  CrtcInfo crtc;
  std::vector<std::uint32_t> connectors;  // the connectors it drove
};

class KmsOutput {
 public:
  // sel.device must outlive the output. flip_timeout_ms bounds every wait for a flip.
  KmsOutput(Selection& sel, int flip_timeout_ms);
  ~KmsOutput();
  KmsOutput(const KmsOutput&) = delete;
  KmsOutput& operator=(const KmsOutput&) = delete;

  // Shows fb_id (damage: changed rectangle, top-left origin; nullptr = all). false + *error on failure.
  bool show(std::uint32_t fb_id, const Rect* damage, std::string* error);
  // Puts the saved CRTC state back (once; later calls do nothing). false + *error when it failed.
  bool restore(std::string* error);

  bool atomic() const { return atomic_; }        // false once atomic was refused: legacy from then on
  bool modeSet() const { return mode_set_; }
  const SavedCrtc& saved() const { return saved_; }

 private:
  bool modesetAtomic(std::uint32_t fb_id, std::string* error);
  bool modesetLegacy(std::uint32_t fb_id, std::string* error);
  bool flip(std::uint32_t fb_id, const Rect* damage, std::string* error);
  bool waitPendingFlip(std::string* error);
  void addPlane(std::uint32_t fb_id);

  DrmDevice& dev_;
  Selection& sel_;
  int flip_timeout_ms_;
  bool atomic_;
  bool mode_set_ = false;
  bool restored_ = false;
  bool flip_pending_ = false;
  std::uint32_t mode_blob_ = 0;
  SavedCrtc saved_;
  std::array<AtomicItem, 24> items_{};  // one commit's items, allocated once
  std::size_t item_count_ = 0;
};

}  // namespace folio::platform::kms
