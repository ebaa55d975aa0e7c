#pragma once
// openKmsDisplay with the DRM call layer and the scanout surface supplied: the tests' way in
// (a fake device, a fake surface), and what openKmsDisplay itself calls with libdrm and GBM/EGL.
#include <memory>

#include "kms/drm_device.h"
#include "kms/kms_display.h"
#include "kms/scanout_surface.h"

namespace folio::platform::kms {

std::unique_ptr<reader::Display> openKmsDisplayWith(DrmSystem& system, const KmsOptions& options,
                                            const ScanoutFactory& make_surface);

}  // namespace folio::platform::kms
