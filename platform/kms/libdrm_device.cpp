// The real DRM call layer: DrmDevice over libdrm on an open /dev/dri/card* descriptor.
#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <xf86drm.h>
#include <xf86drmMode.h>

#include "kms/drm_device.h"

namespace folio::platform::kms {
namespace {

class LibdrmDevice final : public DrmDevice {
 public:
  LibdrmDevice(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  ~LibdrmDevice() override { close(fd_); }

  const std::string& path() const override { return path_; }
  int fd() const override { return fd_; }

  int setClientCap(std::uint64_t cap, std::uint64_t value) override {
    return drmSetClientCap(fd_, cap, value) == 0 ? 0 : -errno;
  }

  bool resources(Resources* out) override {
    drmModeRes* res = drmModeGetResources(fd_);
    if (!res) return false;
    out->crtcs.assign(res->crtcs, res->crtcs + res->count_crtcs);
    out->connectors.assign(res->connectors, res->connectors + res->count_connectors);
    out->encoders.assign(res->encoders, res->encoders + res->count_encoders);
    drmModeFreeResources(res);
    return true;
  }

  bool connector(std::uint32_t id, ConnectorInfo* out) override {
    drmModeConnector* c = drmModeGetConnector(fd_, id);
    if (!c) return false;
    out->id = c->connector_id;
    const char* type = drmModeGetConnectorTypeName(c->connector_type);
    out->name = std::string(type ? type : "Unknown") + "-" + std::to_string(c->connector_type_id);
    out->connected = c->connection == DRM_MODE_CONNECTED;
    out->encoder_id = c->encoder_id;
    out->encoders.assign(c->encoders, c->encoders + c->count_encoders);
    out->modes.assign(c->modes, c->modes + c->count_modes);
    drmModeFreeConnector(c);
    return true;
  }

  bool encoder(std::uint32_t id, EncoderInfo* out) override {
    drmModeEncoder* e = drmModeGetEncoder(fd_, id);
    if (!e) return false;
    *out = {e->encoder_id, e->crtc_id, e->possible_crtcs};
    drmModeFreeEncoder(e);
    return true;
  }

  bool crtc(std::uint32_t id, CrtcInfo* out) override {
    drmModeCrtc* c = drmModeGetCrtc(fd_, id);
    if (!c) return false;
    out->id = c->crtc_id;
    out->fb_id = c->buffer_id;
    out->x = c->x;
    out->y = c->y;
    out->mode_valid = c->mode_valid != 0;
    out->mode = c->mode;
    drmModeFreeCrtc(c);
    return true;
  }

  bool planes(std::vector<PlaneInfo>* out) override {
    drmModePlaneRes* res = drmModeGetPlaneResources(fd_);
    if (!res) return false;
    out->clear();
    for (std::uint32_t i = 0; i < res->count_planes; ++i) {
      drmModePlane* p = drmModeGetPlane(fd_, res->planes[i]);
      if (!p) continue;
      out->push_back({p->plane_id, p->crtc_id, p->fb_id, p->possible_crtcs});
      drmModeFreePlane(p);
    }
    drmModeFreePlaneResources(res);
    return true;
  }

  bool properties(std::uint32_t object_id, std::uint32_t object_type,
                  std::vector<Property>* out) override {
    drmModeObjectProperties* props = drmModeObjectGetProperties(fd_, object_id, object_type);
    if (!props) return false;
    out->clear();
    for (std::uint32_t i = 0; i < props->count_props; ++i) {
      drmModePropertyRes* p = drmModeGetProperty(fd_, props->props[i]);
      if (!p) continue;
      out->push_back({p->prop_id, p->name, props->prop_values[i]});
      drmModeFreeProperty(p);
    }
    drmModeFreeObjectProperties(props);
    return true;
  }

  int createBlob(const void* data, std::size_t size, std::uint32_t* blob_id) override {
    return drmModeCreatePropertyBlob(fd_, data, size, blob_id);
  }
  int destroyBlob(std::uint32_t blob_id) override { return drmModeDestroyPropertyBlob(fd_, blob_id); }

  int atomicCommit(const AtomicItem* items, std::size_t count, std::uint32_t flags) override {
    drmModeAtomicReq* req = request();
    if (!req) return -ENOMEM;
    drmModeAtomicSetCursor(req, 0);
    for (std::size_t i = 0; i < count; ++i)
      if (drmModeAtomicAddProperty(req, items[i].object_id, items[i].property_id, items[i].value) < 0)
        return -EINVAL;
    const int ret = drmModeAtomicCommit(fd_, req, flags, this);
    return ret == 0 ? 0 : (ret < 0 && errno ? -errno : ret);
  }

  int addFb(std::uint32_t width, std::uint32_t height, std::uint32_t fourcc, std::uint32_t handle,
            std::uint32_t pitch, std::uint32_t* fb_id) override {
    const std::uint32_t handles[4] = {handle, 0, 0, 0}, pitches[4] = {pitch, 0, 0, 0},
                        offsets[4] = {0, 0, 0, 0};
    return drmModeAddFB2(fd_, width, height, fourcc, handles, pitches, offsets, fb_id, 0) == 0 ? 0
                                                                                              : -errno;
  }
  int removeFb(std::uint32_t fb_id) override { return drmModeRmFB(fd_, fb_id) == 0 ? 0 : -errno; }

  int setCrtc(std::uint32_t crtc_id, std::uint32_t fb_id, std::uint32_t x, std::uint32_t y,
              const std::uint32_t* connectors, int count, const drmModeModeInfo* mode) override {
    const int ret = drmModeSetCrtc(fd_, crtc_id, fb_id, x, y, const_cast<std::uint32_t*>(connectors),
                                   count, const_cast<drmModeModeInfo*>(mode));
    return ret == 0 ? 0 : -errno;
  }
  int pageFlip(std::uint32_t crtc_id, std::uint32_t fb_id, std::uint32_t flags) override {
    return drmModePageFlip(fd_, crtc_id, fb_id, flags, this) == 0 ? 0 : -errno;
  }

  int waitFlip(int timeout_ms) override {
    flipped_ = false;
    drmEventContext ctx{};
    ctx.version = 2;
    ctx.page_flip_handler = [](int, unsigned, unsigned, unsigned, void* user) {
      static_cast<LibdrmDevice*>(user)->flipped_ = true;
    };
    pollfd pfd{fd_, POLLIN, 0};
    const int ready = poll(&pfd, 1, timeout_ms);
    if (ready < 0) return -errno;
    if (ready == 0) return 0;
    if (drmHandleEvent(fd_, &ctx) != 0) return -EIO;
    return flipped_ ? 1 : 0;
  }

 private:
  // One request, allocated at the first commit and reused (no allocation per frame).
  drmModeAtomicReq* request() {
    if (!req_) req_.reset(drmModeAtomicAlloc());
    return req_.get();
  }
  struct ReqFree {
    void operator()(drmModeAtomicReq* r) const { drmModeAtomicFree(r); }
  };

  std::string path_;
  int fd_;
  bool flipped_ = false;
  std::unique_ptr<drmModeAtomicReq, ReqFree> req_;
};

class LibdrmSystem final : public DrmSystem {
 public:
  std::vector<std::string> cards() override {
    std::vector<std::pair<int, std::string>> found;
    if (DIR* dir = opendir("/dev/dri")) {
      while (const dirent* e = readdir(dir)) {
        int n = 0;
        char tail = 0;
        if (std::sscanf(e->d_name, "card%d%c", &n, &tail) == 1)
          found.emplace_back(n, std::string("/dev/dri/") + e->d_name);
      }
      closedir(dir);
    }
    std::sort(found.begin(), found.end());
    std::vector<std::string> paths;
    for (auto& f : found) paths.push_back(f.second);
    return paths;
  }

  std::unique_ptr<DrmDevice> open(const std::string& path, std::string* error) override {
    const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) {
      *error = std::strerror(errno);
      return nullptr;
    }
    return std::make_unique<LibdrmDevice>(path, fd);
  }
};

}  // namespace

std::unique_ptr<DrmSystem> makeLibdrmSystem() { return std::make_unique<LibdrmSystem>(); }

}  // namespace folio::platform::kms
