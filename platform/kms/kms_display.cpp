// KmsDisplay: reader::Display over a chosen CRTC (kms_choice), a scanout surface (GBM + EGL) and
// the output logic (kms_output): each swapped buffer becomes a DRM framebuffer once, then flips.
#include "kms/kms_display.h"

#include <array>
#include <cstdio>
#include <string>

#include "kms/kms_choice.h"
#include "kms/kms_output.h"
#include "kms/kms_testing.h"

namespace folio::platform {

bool parseModeString(const std::string& text, int* width, int* height, int* refresh_hz) {
  int w = 0, h = 0, r = 0, used = 0;
  const char* s = text.c_str();
  if (std::sscanf(s, "%d%*[x]%d%n", &w, &h, &used) != 2) return false;
  if (s[used] == '@') {
    int used_r = 0;
    if (std::sscanf(s + used + 1, "%d%n", &r, &used_r) != 1 || r <= 0) return false;
    used += 1 + used_r;
  }
  // sscanf's %d takes signs and spaces: accept digits only.
  for (const char* c = s; c < s + used; ++c)
    if (!(*c >= '0' && *c <= '9') && *c != 'x' && *c != '@') return false;
  if (s[used] != '\0' || w <= 0 || h <= 0) return false;
  *width = w;
  *height = h;
  *refresh_hz = r;
  return true;
}

namespace kms {
namespace {

class KmsDisplay final : public reader::Display {
 public:
  KmsDisplay(Selection sel, const KmsOptions& options, const ScanoutFactory& make_surface)
      : sel_(std::move(sel)), width_(sel_.mode.hdisplay), height_(sel_.mode.vdisplay) {
    surface_ = make_surface(*sel_.device, width_, height_);
    output_ = std::make_unique<KmsOutput>(sel_, options.flip_timeout_ms);
    // Mode set now, on a cleared frame, so a bad mode or refused commit is an error at open time.
    beginFrame();
    std::string error;
    if (!showFrame(nullptr, &error)) {
      teardown();
      throw KmsError(error);
    }
  }

  ~KmsDisplay() override { teardown(); }

  int width() const override { return width_; }
  int height() const override { return height_; }
  void beginFrame() override { surface_->beginFrame(); }

  bool present(const Rect* damage) override {
    // Nothing changed on screen: no flip (a commit has no way to say "no damage": FB_DAMAGE_CLIPS
    // unset means all). The frame store keeps what was drawn; the next flip copies all of it.
    if (damage && damage->intersected({0, 0, width_, height_}).empty()) return true;
    std::string error;
    if (showFrame(damage, &error)) return true;
    if (error != last_error_) std::fprintf(stderr, "folio: display: %s\n", error.c_str());
    last_error_ = error;
    return false;
  }

 private:
  struct FbEntry {
    const void* key = nullptr;
    std::uint32_t fb = 0;
  };

  bool showFrame(const Rect* damage, std::string* error) {
    ScanoutBuffer buf;
    if (!surface_->swap(&buf, error)) return false;
    const std::uint32_t fb = framebufferFor(buf, error);
    if (!fb || !output_->show(fb, damage, error)) {
      surface_->release(buf.key);
      return false;
    }
    // The buffer shown before is off screen now: GBM may hand it out again.
    if (on_screen_) surface_->release(on_screen_);
    on_screen_ = buf.key;
    return true;
  }

  // A GBM surface cycles through a few buffers: each gets its framebuffer once.
  std::uint32_t framebufferFor(const ScanoutBuffer& buf, std::string* error) {
    for (const FbEntry& e : fbs_)
      if (e.key == buf.key) return e.fb;
    for (FbEntry& e : fbs_) {
      if (e.key) continue;
      const int ret = sel_.device->addFb(buf.width, buf.height, buf.fourcc, buf.handle, buf.pitch, &e.fb);
      if (ret != 0) {
        *error = sel_.device->path() + ": cannot add a " + std::to_string(buf.width) + "x" +
                 std::to_string(buf.height) + " framebuffer (drmModeAddFB2 failed)";
        e.fb = 0;
        return 0;
      }
      e.key = buf.key;
      return e.fb;
    }
    *error = "the scanout surface uses more than " + std::to_string(fbs_.size()) + " buffers";
    return 0;
  }

  // Restore first (the CRTC must stop scanning our buffers), then drop framebuffers and buffers.
  void teardown() {
    if (!output_) return;
    std::string error;
    if (!output_->restore(&error)) std::fprintf(stderr, "folio: display: %s\n", error.c_str());
    output_.reset();
    for (FbEntry& e : fbs_)
      if (e.fb) sel_.device->removeFb(e.fb), e = {};
    if (on_screen_) surface_->release(on_screen_);
    on_screen_ = nullptr;
    surface_.reset();
  }

  Selection sel_;
  int width_, height_;
  std::unique_ptr<ScanoutSurface> surface_;
  std::unique_ptr<KmsOutput> output_;
  std::array<FbEntry, 8> fbs_{};
  const void* on_screen_ = nullptr;
  std::string last_error_;
};

}  // namespace

std::unique_ptr<reader::Display> openKmsDisplayWith(DrmSystem& system, const KmsOptions& options,
                                            const ScanoutFactory& make_surface) {
  return std::make_unique<KmsDisplay>(choose(system, options), options, make_surface);
}

}  // namespace kms

std::unique_ptr<reader::Display> openKmsDisplay(const KmsOptions& options) {
  const std::unique_ptr<kms::DrmSystem> system = kms::makeLibdrmSystem();
  return kms::openKmsDisplayWith(*system, options, kms::makeGbmEglSurface);
}

}  // namespace folio::platform
