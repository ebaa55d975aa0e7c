#pragma once
// A fake DRM device for the KMS tests: cards with connectors, encoders, CRTCs and planes whose state
// changes the way the kernel's does for the calls the backend makes (atomic commits apply their
// properties, SETCRTC and page flips change what a CRTC scans out, removing a framebuffer that is on
// screen switches the CRTC off, a second flip while one is pending is -EBUSY). Every commit is logged
// with the content of the blobs it referenced, so tests can check FB_DAMAGE_CLIPS after the fact.
#include <cerrno>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <xf86drm.h>
#include <xf86drmMode.h>

#include "kms/drm_device.h"
#include "kms/scanout_surface.h"

namespace folio::test {

using namespace folio::platform::kms;

// Property ids of the fake (unique across object kinds, as in the kernel).
enum FakeProp : std::uint32_t {
  kConnCrtcId = 101,
  kCrtcModeId = 201, kCrtcActive = 202,
  kPlaneType = 300, kPlaneFbId, kPlaneCrtcId, kPlaneSrcX, kPlaneSrcY, kPlaneSrcW, kPlaneSrcH,
  kPlaneCrtcX, kPlaneCrtcY, kPlaneCrtcW, kPlaneCrtcH, kPlaneDamageClips,
};

inline drmModeModeInfo fakeMode(int w, int h, int hz, bool preferred = false) {
  drmModeModeInfo m{};
  m.hdisplay = static_cast<std::uint16_t>(w);
  m.vdisplay = static_cast<std::uint16_t>(h);
  m.htotal = static_cast<std::uint16_t>(w + 100);
  m.vtotal = static_cast<std::uint16_t>(h + 20);
  m.clock = static_cast<std::uint32_t>(static_cast<long long>(m.htotal) * m.vtotal * hz / 1000);
  m.vrefresh = static_cast<std::uint32_t>(hz);
  m.type = DRM_MODE_TYPE_DRIVER | (preferred ? DRM_MODE_TYPE_PREFERRED : 0);
  std::snprintf(m.name, sizeof m.name, "%dx%d", w, h);
  return m;
}

struct FakeCommit {
  std::vector<AtomicItem> items;
  std::uint32_t flags = 0;
  std::map<std::uint32_t, std::vector<unsigned char>> blobs;  // blobs referenced, at commit time

  bool has(std::uint32_t object, std::uint32_t prop, std::uint64_t* value = nullptr) const {
    for (const AtomicItem& it : items)
      if (it.object_id == object && it.property_id == prop) {
        if (value) *value = it.value;
        return true;
      }
    return false;
  }
};

struct FakeCard {
  std::string path;
  bool accept_atomic_cap = true;
  bool refuse_atomic_commit = false;   // the cap is accepted but every commit fails (-EINVAL)
  bool plane_has_damage_clips = true;
  bool deliver_flip_events = true;
  int eintr_before_event = 0;          // waitFlip returns -EINTR this many times first
  bool fail_setcrtc = false;          // every SETCRTC fails with -EINVAL
  int setcrtc_error = 0;              // or with this (e.g. -EACCES: not the DRM master)

  std::vector<ConnectorInfo> connectors;
  std::vector<EncoderInfo> encoders;
  std::vector<CrtcInfo> crtcs;
  std::vector<PlaneInfo> planes;
  std::map<std::uint32_t, std::uint64_t> plane_types;  // plane id -> DRM_PLANE_TYPE_*

  // State the backend changes.
  std::map<std::uint32_t, std::vector<unsigned char>> blobs;
  std::map<std::uint32_t, std::uint32_t> fbs;  // fb id -> buffer handle
  int pending_flips = 0;
  std::uint32_t next_id = 1000;
  std::vector<FakeCommit> commits;
  int legacy_setcrtc_calls = 0, legacy_flips = 0;
  bool atomic_cap = false;

  CrtcInfo* crtc(std::uint32_t id) {
    for (CrtcInfo& c : crtcs)
      if (c.id == id) return &c;
    return nullptr;
  }
  EncoderInfo* encoder(std::uint32_t id) {
    for (EncoderInfo& e : encoders)
      if (e.id == id) return &e;
    return nullptr;
  }
  ConnectorInfo* connector(std::uint32_t id) {
    for (ConnectorInfo& c : connectors)
      if (c.id == id) return &c;
    return nullptr;
  }
  PlaneInfo* plane(std::uint32_t id) {
    for (PlaneInfo& p : planes)
      if (p.id == id) return &p;
    return nullptr;
  }
  // The connectors a CRTC drives, through their current encoders.
  std::vector<std::uint32_t> connectorsOn(std::uint32_t crtc_id) {
    std::vector<std::uint32_t> ids;
    for (ConnectorInfo& c : connectors)
      if (EncoderInfo* e = encoder(c.encoder_id); e && e->crtc_id == crtc_id) ids.push_back(c.id);
    return ids;
  }
  void route(std::uint32_t connector_id, std::uint32_t crtc_id) {
    ConnectorInfo* c = connector(connector_id);
    if (!c) return;
    if (!c->encoder_id && !c->encoders.empty()) c->encoder_id = c->encoders.front();
    if (EncoderInfo* e = encoder(c->encoder_id)) e->crtc_id = crtc_id;
    if (!crtc_id) c->encoder_id = 0;
  }
};

// A card with one CRTC (id 50) that shows framebuffer 42 (fbcon) in `current`, one primary plane
// (60), one encoder per connector.
inline std::shared_ptr<FakeCard> makeCard(const std::string& path, std::vector<ConnectorInfo> connectors,
                                          const drmModeModeInfo* current = nullptr) {
  auto card = std::make_shared<FakeCard>();
  card->path = path;
  CrtcInfo crtc;
  crtc.id = 50;
  if (current) {
    crtc.mode_valid = true;
    crtc.mode = *current;
    crtc.fb_id = 42;
    card->fbs[42] = 4242;
  }
  card->crtcs.push_back(crtc);
  card->planes.push_back({60, current ? 50u : 0u, current ? 42u : 0u, 1u});
  card->plane_types[60] = DRM_PLANE_TYPE_PRIMARY;
  card->planes.push_back({61, 0, 0, 1u});  // an overlay: must not be chosen
  card->plane_types[61] = DRM_PLANE_TYPE_OVERLAY;
  std::uint32_t enc = 30;
  for (ConnectorInfo& c : connectors) {
    c.encoders = {enc};
    card->encoders.push_back({enc, 0, 1u});
    ++enc;
  }
  card->connectors = std::move(connectors);
  if (current)  // the first connected connector is on the CRTC
    for (ConnectorInfo& c : card->connectors)
      if (c.connected) {
        card->route(c.id, 50);
        break;
      }
  return card;
}

inline ConnectorInfo fakeConnector(std::uint32_t id, const std::string& name, bool connected,
                                   std::vector<drmModeModeInfo> modes) {
  ConnectorInfo c;
  c.id = id;
  c.name = name;
  c.connected = connected;
  c.modes = std::move(modes);
  return c;
}

class FakeDevice final : public DrmDevice {
 public:
  explicit FakeDevice(std::shared_ptr<FakeCard> card) : card_(std::move(card)) {}
  const std::string& path() const override { return card_->path; }
  int fd() const override { return -1; }

  int setClientCap(std::uint64_t cap, std::uint64_t value) override {
    if (cap == DRM_CLIENT_CAP_ATOMIC) {
      if (!card_->accept_atomic_cap) return -EOPNOTSUPP;
      card_->atomic_cap = value != 0;
    }
    return 0;
  }
  bool resources(Resources* out) override {
    out->crtcs.clear(), out->connectors.clear(), out->encoders.clear();
    for (auto& c : card_->crtcs) out->crtcs.push_back(c.id);
    for (auto& c : card_->connectors) out->connectors.push_back(c.id);
    for (auto& e : card_->encoders) out->encoders.push_back(e.id);
    return true;
  }
  bool connector(std::uint32_t id, ConnectorInfo* out) override {
    const ConnectorInfo* c = card_->connector(id);
    if (c) *out = *c;
    return c != nullptr;
  }
  bool encoder(std::uint32_t id, EncoderInfo* out) override {
    const EncoderInfo* e = card_->encoder(id);
    if (e) *out = *e;
    return e != nullptr;
  }
  bool crtc(std::uint32_t id, CrtcInfo* out) override {
    const CrtcInfo* c = card_->crtc(id);
    if (c) *out = *c;
    return c != nullptr;
  }
  bool planes(std::vector<PlaneInfo>* out) override {
    *out = card_->planes;
    return true;
  }
  bool properties(std::uint32_t id, std::uint32_t type, std::vector<Property>* out) override {
    out->clear();
    if (type == DRM_MODE_OBJECT_CONNECTOR && card_->connector(id)) {
      out->push_back({kConnCrtcId, "CRTC_ID", 0});
    } else if (type == DRM_MODE_OBJECT_CRTC && card_->crtc(id)) {
      out->push_back({kCrtcModeId, "MODE_ID", 0});
      out->push_back({kCrtcActive, "ACTIVE", 0});
    } else if (type == DRM_MODE_OBJECT_PLANE && card_->plane(id)) {
      if (!card_->atomic_cap) return true;  // plane properties need the atomic cap, as in the kernel
      out->push_back({kPlaneType, "type", card_->plane_types[id]});
      const char* names[] = {"FB_ID", "CRTC_ID", "SRC_X", "SRC_Y", "SRC_W", "SRC_H",
                             "CRTC_X", "CRTC_Y", "CRTC_W", "CRTC_H"};
      for (std::uint32_t i = 0; i < 10; ++i) out->push_back({kPlaneFbId + i, names[i], 0});
      if (card_->plane_has_damage_clips) out->push_back({kPlaneDamageClips, "FB_DAMAGE_CLIPS", 0});
    } else {
      return false;
    }
    return true;
  }

  int createBlob(const void* data, std::size_t size, std::uint32_t* blob_id) override {
    if (!size) return -EINVAL;
    const auto* bytes = static_cast<const unsigned char*>(data);
    *blob_id = card_->next_id++;
    card_->blobs[*blob_id].assign(bytes, bytes + size);
    return 0;
  }
  int destroyBlob(std::uint32_t blob_id) override { return card_->blobs.erase(blob_id) ? 0 : -ENOENT; }

  int atomicCommit(const AtomicItem* items, std::size_t count, std::uint32_t flags) override {
    if (!card_->atomic_cap) return -EACCES;
    FakeCommit commit;
    commit.items.assign(items, items + count);
    commit.flags = flags;
    // Validate everything first: all or nothing.
    for (const AtomicItem& it : commit.items) {
      if (it.property_id == kCrtcModeId || it.property_id == kPlaneDamageClips) {
        if (!it.value) continue;
        const auto blob = card_->blobs.find(static_cast<std::uint32_t>(it.value));
        if (blob == card_->blobs.end()) return -EINVAL;
        if (it.property_id == kCrtcModeId && blob->second.size() != sizeof(drmModeModeInfo)) return -EINVAL;
        if (it.property_id == kPlaneDamageClips && blob->second.size() % sizeof(drm_mode_rect)) return -EINVAL;
        commit.blobs[blob->first] = blob->second;
      }
      if (it.property_id == kPlaneFbId && it.value && !card_->fbs.count(static_cast<std::uint32_t>(it.value)))
        return -EINVAL;
    }
    card_->commits.push_back(commit);  // refused commits are logged too (flags show what was tried)
    if (card_->refuse_atomic_commit) return -EINVAL;
    const bool modeset = std::any_of(commit.items.begin(), commit.items.end(), [](const AtomicItem& it) {
      return it.property_id == kCrtcModeId || it.property_id == kConnCrtcId || it.property_id == kCrtcActive;
    });
    if (modeset && !(flags & DRM_MODE_ATOMIC_ALLOW_MODESET)) return -EINVAL;
    if ((flags & DRM_MODE_PAGE_FLIP_EVENT) && card_->pending_flips) return -EBUSY;
    for (const AtomicItem& it : commit.items) {
      const auto v32 = static_cast<std::uint32_t>(it.value);
      if (it.property_id == kConnCrtcId) {
        card_->route(it.object_id, v32);
      } else if (it.property_id == kCrtcModeId) {
        CrtcInfo* c = card_->crtc(it.object_id);
        c->mode_valid = v32 != 0;
        if (v32) std::memcpy(&c->mode, card_->blobs[v32].data(), sizeof c->mode);
      } else if (it.property_id == kPlaneFbId) {
        card_->plane(it.object_id)->fb_id = v32;
      } else if (it.property_id == kPlaneCrtcId) {
        card_->plane(it.object_id)->crtc_id = v32;
      }
    }
    // A primary plane's framebuffer is what its CRTC scans out.
    for (const PlaneInfo& p : card_->planes)
      if (card_->plane_types[p.id] == DRM_PLANE_TYPE_PRIMARY && p.crtc_id)
        if (CrtcInfo* c = card_->crtc(p.crtc_id)) c->fb_id = p.fb_id, c->x = 0, c->y = 0;
    if (flags & DRM_MODE_PAGE_FLIP_EVENT) ++card_->pending_flips;
    return 0;
  }

  int addFb(std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t handle, std::uint32_t,
            std::uint32_t* fb_id) override {
    *fb_id = card_->next_id++;
    card_->fbs[*fb_id] = handle;
    return 0;
  }
  int removeFb(std::uint32_t fb_id) override {
    if (!card_->fbs.erase(fb_id)) return -ENOENT;
    // The kernel switches off whatever still scans the framebuffer out.
    for (CrtcInfo& c : card_->crtcs)
      if (c.fb_id == fb_id) c.fb_id = 0, c.mode_valid = false;
    for (PlaneInfo& p : card_->planes)
      if (p.fb_id == fb_id) p.fb_id = 0, p.crtc_id = 0;
    return 0;
  }

  int setCrtc(std::uint32_t crtc_id, std::uint32_t fb_id, std::uint32_t x, std::uint32_t y,
              const std::uint32_t* connectors, int count, const drmModeModeInfo* mode) override {
    ++card_->legacy_setcrtc_calls;
    if (card_->fail_setcrtc) return -EINVAL;
    if (card_->setcrtc_error) return card_->setcrtc_error;
    CrtcInfo* c = card_->crtc(crtc_id);
    if (!c) return -ENOENT;
    if (fb_id && !card_->fbs.count(fb_id)) return -ENOENT;
    for (std::uint32_t id : card_->connectorsOn(crtc_id)) card_->route(id, 0);
    if (!fb_id) {
      c->fb_id = 0, c->mode_valid = false, c->x = c->y = 0;
      return 0;
    }
    c->fb_id = fb_id, c->x = x, c->y = y, c->mode_valid = true, c->mode = *mode;
    for (int i = 0; i < count; ++i) card_->route(connectors[i], crtc_id);
    for (PlaneInfo& p : card_->planes)
      if (card_->plane_types[p.id] == DRM_PLANE_TYPE_PRIMARY && (p.possible_crtcs & 1u)) p.fb_id = fb_id, p.crtc_id = crtc_id;
    return 0;
  }
  int pageFlip(std::uint32_t crtc_id, std::uint32_t fb_id, std::uint32_t flags) override {
    ++card_->legacy_flips;
    CrtcInfo* c = card_->crtc(crtc_id);
    if (!c || !c->mode_valid || !card_->fbs.count(fb_id)) return -EINVAL;
    if (card_->pending_flips) return -EBUSY;
    c->fb_id = fb_id;
    if (flags & DRM_MODE_PAGE_FLIP_EVENT) ++card_->pending_flips;
    return 0;
  }

  int waitFlip(int) override {
    if (card_->eintr_before_event > 0) {
      --card_->eintr_before_event;
      return -EINTR;
    }
    if (!card_->deliver_flip_events || !card_->pending_flips) return 0;
    --card_->pending_flips;
    return 1;
  }

 private:
  std::shared_ptr<FakeCard> card_;
};

class FakeSystem final : public DrmSystem {
 public:
  std::vector<std::shared_ptr<FakeCard>> cards_;
  std::vector<std::string> unopenable;  // paths that exist but cannot be opened

  std::vector<std::string> cards() override {
    std::vector<std::string> paths;
    for (auto& c : cards_) paths.push_back(c->path);
    return paths;
  }
  std::unique_ptr<DrmDevice> open(const std::string& path, std::string* error) override {
    for (auto& u : unopenable)
      if (u == path) {
        *error = "Permission denied";
        return nullptr;
      }
    for (auto& c : cards_)
      if (c->path == path) return std::make_unique<FakeDevice>(c);
    *error = "No such file or directory";
    return nullptr;
  }
};

// A scanout surface cycling through three buffers, like a GBM surface: a buffer stays locked from
// swap() until release(); with all three locked, swap() fails.
struct FakeSurfaceLog {
  int frames_begun = 0, swaps = 0, locked = 0, max_locked = 0;
  bool destroyed = false;
};

class FakeSurface final : public ScanoutSurface {
 public:
  FakeSurface(int w, int h, std::shared_ptr<FakeSurfaceLog> log) : w_(w), h_(h), log_(std::move(log)) {}
  ~FakeSurface() override { log_->destroyed = true; }
  void beginFrame() override { ++log_->frames_begun; }
  bool swap(ScanoutBuffer* front, std::string* error) override {
    for (int i = 0; i < 3; ++i) {
      const int b = (next_ + i) % 3;
      if (locked_[b]) continue;
      locked_[b] = true;
      next_ = (b + 1) % 3;
      ++log_->swaps;
      log_->max_locked = std::max(log_->max_locked, ++log_->locked);
      *front = {&locked_[b], static_cast<std::uint32_t>(b + 1), static_cast<std::uint32_t>(w_ * 4),
                static_cast<std::uint32_t>(w_), static_cast<std::uint32_t>(h_), 0x34325258 /* XR24 */};
      return true;
    }
    *error = "no free buffer";
    return false;
  }
  void release(const void* key) override {
    for (bool& l : locked_)
      if (&l == key && l) {
        l = false;
        --log_->locked;
      }
  }

 private:
  int w_, h_;
  std::shared_ptr<FakeSurfaceLog> log_;
  bool locked_[3] = {false, false, false};
  int next_ = 0;
};

inline ScanoutFactory fakeSurfaces(std::shared_ptr<FakeSurfaceLog> log) {
  return [log](DrmDevice&, int w, int h) { return std::make_unique<FakeSurface>(w, h, log); };
}

inline bool sameMode(const drmModeModeInfo& a, const drmModeModeInfo& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace folio::test
