#pragma once
// Where frames are drawn and which buffer to scan out: the GBM surface with EGL in the real backend
// (gbm_egl_surface.cpp), a fake in tests. KmsDisplay turns each buffer into a DRM framebuffer once.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "kms/drm_device.h"

namespace folio::platform::kms {

struct ScanoutBuffer {
  const void* key = nullptr;  // identifies the buffer (the gbm_bo); the same buffer comes back
  std::uint32_t handle = 0, pitch = 0, width = 0, height = 0, fourcc = 0;
};

class ScanoutSurface {
 public:
  virtual ~ScanoutSurface() = default;
  // Context current, the persistent frame store bound.
  virtual void beginFrame() = 0;
  // Copies the frame store to a scanout buffer, swaps, and returns the new front buffer (locked
  // until release()). false + *error on failure.
  virtual bool swap(ScanoutBuffer* front, std::string* error) = 0;
  virtual void release(const void* key) = 0;
};

// Creates the surface for a mode (width x height); throws KmsError naming what failed.
using ScanoutFactory = std::function<std::unique_ptr<ScanoutSurface>(DrmDevice&, int width, int height)>;

std::unique_ptr<ScanoutSurface> makeGbmEglSurface(DrmDevice& device, int width, int height);

}  // namespace folio::platform::kms
