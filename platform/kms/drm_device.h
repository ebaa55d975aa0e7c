#pragma once
// The thin DRM call layer: exactly the libdrm calls the KMS backend uses, as one small interface over
// plain structs, so the choice, commit and restore logic runs against a fake device in tests.
// The real implementation (libdrm_device.cpp) is a line or two per call. Return values follow
// libdrm: 0 or a positive id on success, a negative errno on failure.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <xf86drmMode.h>

namespace folio::platform::kms {

struct ConnectorInfo {
  std::uint32_t id = 0;
  std::string name;           // "HDMI-A-1", "DSI-1", ... (type name + "-" + type id)
  bool connected = false;
  std::uint32_t encoder_id = 0;  // current encoder (0: none)
  std::vector<std::uint32_t> encoders;  // possible encoders
  std::vector<drmModeModeInfo> modes;
};

struct EncoderInfo {
  std::uint32_t id = 0;
  std::uint32_t crtc_id = 0;         // current CRTC (0: none)
  std::uint32_t possible_crtcs = 0;  // bit i: the i-th CRTC of Resources::crtcs
};

struct CrtcInfo {
  std::uint32_t id = 0;
  std::uint32_t fb_id = 0;
  std::uint32_t x = 0, y = 0;
  bool mode_valid = false;
  drmModeModeInfo mode{};
};

struct PlaneInfo {
  std::uint32_t id = 0;
  std::uint32_t crtc_id = 0;
  std::uint32_t fb_id = 0;
  std::uint32_t possible_crtcs = 0;
};

struct Resources {
  std::vector<std::uint32_t> crtcs, connectors, encoders;
};

struct Property {
  std::uint32_t id = 0;
  std::string name;
  std::uint64_t value = 0;
};

// One atomic request: (object, property, value) triples, applied all or nothing.
struct AtomicItem {
  std::uint32_t object_id = 0, property_id = 0;
  std::uint64_t value = 0;
};

class DrmDevice {
 public:
  virtual ~DrmDevice() = default;
  virtual const std::string& path() const = 0;

  virtual int setClientCap(std::uint64_t cap, std::uint64_t value) = 0;
  virtual bool resources(Resources* out) = 0;
  virtual bool connector(std::uint32_t id, ConnectorInfo* out) = 0;
  virtual bool encoder(std::uint32_t id, EncoderInfo* out) = 0;
  virtual bool crtc(std::uint32_t id, CrtcInfo* out) = 0;
  virtual bool planes(std::vector<PlaneInfo>* out) = 0;
  // DRM_MODE_OBJECT_CONNECTOR / _CRTC / _PLANE.
  virtual bool properties(std::uint32_t object_id, std::uint32_t object_type,
                          std::vector<Property>* out) = 0;

  virtual int createBlob(const void* data, std::size_t size, std::uint32_t* blob_id) = 0;
  virtual int destroyBlob(std::uint32_t blob_id) = 0;
  // flags: DRM_MODE_ATOMIC_* / DRM_MODE_PAGE_FLIP_EVENT. items may repeat objects.
  virtual int atomicCommit(const AtomicItem* items, std::size_t count, std::uint32_t flags) = 0;

  // drmModeAddFB2 with one plane (handle, pitch, offset 0).
  virtual int addFb(std::uint32_t width, std::uint32_t height, std::uint32_t fourcc,
                    std::uint32_t handle, std::uint32_t pitch, std::uint32_t* fb_id) = 0;
  virtual int removeFb(std::uint32_t fb_id) = 0;

  // Legacy modesetting.
  virtual int setCrtc(std::uint32_t crtc_id, std::uint32_t fb_id, std::uint32_t x, std::uint32_t y,
                      const std::uint32_t* connectors, int count, const drmModeModeInfo* mode) = 0;
  virtual int pageFlip(std::uint32_t crtc_id, std::uint32_t fb_id, std::uint32_t flags) = 0;

  // Waits up to timeout_ms for the page-flip event of the last commit/flip with PAGE_FLIP_EVENT.
  // 1: it arrived; 0: timeout; negative errno: error (-EINTR when a signal interrupted the wait).
  virtual int waitFlip(int timeout_ms) = 0;
  // The GBM device is created on this descriptor (-1 for a fake device).
  virtual int fd() const = 0;
};

// Which cards exist and how to open one (the real one lists /dev/dri/card*).
class DrmSystem {
 public:
  virtual ~DrmSystem() = default;
  virtual std::vector<std::string> cards() = 0;  // sorted by number: card0, card1, ..., card10
  // nullptr and *error set (e.g. "Permission denied") when the card cannot be opened.
  virtual std::unique_ptr<DrmDevice> open(const std::string& path, std::string* error) = 0;
};

std::unique_ptr<DrmSystem> makeLibdrmSystem();

}  // namespace folio::platform::kms
