// Card, connector, mode, CRTC and plane choice (kms_choice.h).
#include "kms/kms_choice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <xf86drm.h>

namespace folio::platform::kms {
namespace {

std::uint32_t findProp(const std::vector<Property>& props, const char* name, std::uint64_t* value = nullptr) {
  for (const Property& p : props)
    if (p.name == name) {
      if (value) *value = p.value;
      return p.id;
    }
  return 0;
}

std::string connectorList(DrmDevice& dev, const Resources& res) {
  std::string list;
  for (std::uint32_t id : res.connectors) {
    ConnectorInfo c;
    if (!dev.connector(id, &c)) continue;
    if (!list.empty()) list += ", ";
    list += c.name + (c.connected ? " (connected)" : "");
  }
  return list.empty() ? "none" : list;
}

// The connector on this card: by name, or the first connected one. Empty id: not found; *why says.
ConnectorInfo findConnector(DrmDevice& dev, const Resources& res, const std::string& name, std::string* why) {
  for (std::uint32_t id : res.connectors) {
    ConnectorInfo c;
    if (!dev.connector(id, &c)) continue;
    if (name.empty() ? c.connected : c.name == name) {
      if (c.connected) return c;
      *why = dev.path() + ": connector " + name + " is not connected";
      return {};
    }
  }
  *why = name.empty() ? dev.path() + ": no connected connector (connectors: " + connectorList(dev, res) + ")"
                      : dev.path() + ": no connector " + name + " (connectors: " + connectorList(dev, res) + ")";
  return {};
}

drmModeModeInfo chooseMode(const ConnectorInfo& c, const std::string& wanted) {
  if (c.modes.empty()) throw KmsError(c.name + ": connected but reports no modes");
  if (wanted.empty()) {
    for (const drmModeModeInfo& m : c.modes)
      if (m.type & DRM_MODE_TYPE_PREFERRED) return m;
    return c.modes.front();
  }
  int w = 0, h = 0, hz = 0;
  if (!parseModeString(wanted, &w, &h, &hz))
    throw KmsError("mode '" + wanted + "': expected WxH or WxH@R (e.g. 1404x1872 or 1920x1080@60)");
  const drmModeModeInfo* best = nullptr;
  for (const drmModeModeInfo& m : c.modes) {
    if (m.hdisplay != w || m.vdisplay != h || (hz != 0 && modeRefreshHz(m) != hz)) continue;
    // Among equals: the preferred one, else the highest refresh.
    if (!best || ((m.type & DRM_MODE_TYPE_PREFERRED) && !(best->type & DRM_MODE_TYPE_PREFERRED)) ||
        (!(best->type & DRM_MODE_TYPE_PREFERRED) && modeRefreshHz(m) > modeRefreshHz(*best)))
      best = &m;
  }
  if (best) return *best;
  std::string list;
  for (const drmModeModeInfo& m : c.modes) {
    const std::string n = modeName(m);
    if (list.find(n) != std::string::npos) continue;
    list += (list.empty() ? "" : ", ") + n;
  }
  throw KmsError(c.name + ": no mode " + wanted + " (modes: " + list + ")");
}

void chooseCrtc(DrmDevice& dev, const Resources& res, Selection* s) {
  auto index_of = [&](std::uint32_t crtc) {
    const auto it = std::find(res.crtcs.begin(), res.crtcs.end(), crtc);
    return it == res.crtcs.end() ? -1 : static_cast<int>(it - res.crtcs.begin());
  };
  // The CRTC already driving the connector, as kmscube does; else the first one an encoder reaches.
  EncoderInfo e;
  if (s->connector.encoder_id && dev.encoder(s->connector.encoder_id, &e) && e.crtc_id &&
      index_of(e.crtc_id) >= 0) {
    s->crtc_id = e.crtc_id;
    s->crtc_index = index_of(e.crtc_id);
    return;
  }
  for (std::uint32_t enc : s->connector.encoders) {
    if (!dev.encoder(enc, &e)) continue;
    for (std::size_t i = 0; i < res.crtcs.size() && i < 32; ++i)
      if (e.possible_crtcs & (1u << i)) {
        s->crtc_id = res.crtcs[i];
        s->crtc_index = static_cast<int>(i);
        return;
      }
  }
  throw KmsError(dev.path() + ": no CRTC can drive connector " + s->connector.name);
}

// The primary plane of the CRTC and the property ids of an atomic commit; false: stay legacy.
bool prepareAtomic(DrmDevice& dev, Selection* s) {
  std::vector<PlaneInfo> planes;
  if (!dev.planes(&planes)) return false;
  std::vector<Property> props;
  for (const PlaneInfo& p : planes) {
    if (!(p.possible_crtcs & (1u << s->crtc_index))) continue;
    std::uint64_t type = 0;
    if (!dev.properties(p.id, DRM_MODE_OBJECT_PLANE, &props) || !findProp(props, "type", &type) ||
        type != DRM_PLANE_TYPE_PRIMARY)
      continue;
    s->plane_id = p.id;
    AtomicProps& a = s->props;
    a.plane_fb_id = findProp(props, "FB_ID");
    a.plane_crtc_id = findProp(props, "CRTC_ID");
    a.plane_src_x = findProp(props, "SRC_X");
    a.plane_src_y = findProp(props, "SRC_Y");
    a.plane_src_w = findProp(props, "SRC_W");
    a.plane_src_h = findProp(props, "SRC_H");
    a.plane_crtc_x = findProp(props, "CRTC_X");
    a.plane_crtc_y = findProp(props, "CRTC_Y");
    a.plane_crtc_w = findProp(props, "CRTC_W");
    a.plane_crtc_h = findProp(props, "CRTC_H");
    a.plane_damage_clips = findProp(props, "FB_DAMAGE_CLIPS");
    break;
  }
  if (!s->plane_id) return false;
  if (!dev.properties(s->crtc_id, DRM_MODE_OBJECT_CRTC, &props)) return false;
  s->props.crtc_mode_id = findProp(props, "MODE_ID");
  s->props.crtc_active = findProp(props, "ACTIVE");
  if (!dev.properties(s->connector.id, DRM_MODE_OBJECT_CONNECTOR, &props)) return false;
  s->props.connector_crtc_id = findProp(props, "CRTC_ID");
  return s->props.complete();
}

}  // namespace

bool AtomicProps::complete() const {
  return connector_crtc_id && crtc_mode_id && crtc_active && plane_fb_id && plane_crtc_id && plane_src_x &&
         plane_src_y && plane_src_w && plane_src_h && plane_crtc_x && plane_crtc_y && plane_crtc_w &&
         plane_crtc_h;
}

int modeRefreshHz(const drmModeModeInfo& m) {
  if (m.vrefresh) return static_cast<int>(m.vrefresh);
  if (!m.htotal || !m.vtotal) return 0;
  return static_cast<int>(std::lround(m.clock * 1000.0 / (static_cast<double>(m.htotal) * m.vtotal)));
}

std::string modeName(const drmModeModeInfo& m) {
  return std::to_string(m.hdisplay) + "x" + std::to_string(m.vdisplay) + "@" +
         std::to_string(modeRefreshHz(m));
}

std::string describeCards(DrmSystem& system) {
  const std::vector<std::string> cards = system.cards();
  if (cards.empty()) return "no DRM card in /dev/dri\n";
  std::string out;
  for (const std::string& path : cards) {
    std::string error;
    std::unique_ptr<DrmDevice> dev = system.open(path, &error);
    if (!dev) {
      out += path + ": cannot open: " + error + "\n";
      continue;
    }
    Resources res;
    if (!dev->resources(&res)) {
      out += path + ": not a KMS device\n";
      continue;
    }
    out += path + ":\n";
    for (std::uint32_t id : res.connectors) {
      ConnectorInfo c;
      if (!dev->connector(id, &c)) continue;
      // Appended piece by piece: `"literal" + std::string&&` trips GCC 12's -Wrestrict (bug 105329).
      out += "  ";
      out += c.name;
      out += c.connected ? " connected" : " disconnected";
      for (const drmModeModeInfo& m : c.modes) {
        out += ' ';
        out += modeName(m);
        if (m.type & DRM_MODE_TYPE_PREFERRED) out += '*';
      }
      out += '\n';
    }
  }
  return out;
}

Selection choose(DrmSystem& system, const KmsOptions& options) {
  std::vector<std::string> cards;
  if (!options.card.empty()) {
    cards.push_back(options.card);
  } else {
    cards = system.cards();
    if (cards.empty()) throw KmsError("no DRM card in /dev/dri (is a KMS driver loaded?)");
  }
  std::string last_why;
  for (const std::string& path : cards) {
    std::string error;
    std::unique_ptr<DrmDevice> dev = system.open(path, &error);
    if (!dev) {
      last_why = path + ": cannot open DRM card: " + error;
      if (!options.card.empty()) throw KmsError(last_why);
      continue;
    }
    // Universal planes let us see the primary plane; atomic implies them on the kernel side.
    const bool atomic_cap = !options.force_legacy && dev->setClientCap(DRM_CLIENT_CAP_ATOMIC, 1) == 0;
    dev->setClientCap(DRM_CLIENT_CAP_UNIVERSAL_PLANES, 1);
    Resources res;
    if (!dev->resources(&res)) {
      last_why = path + ": not a KMS device (no mode-setting resources)";
      if (!options.card.empty()) throw KmsError(last_why);
      continue;
    }
    Selection s;
    s.connector = findConnector(*dev, res, options.connector, &last_why);
    if (!s.connector.id) {
      // A named connector or card that fails is the answer; otherwise try the next card.
      if (!options.card.empty() || (!options.connector.empty() && cards.size() == 1)) throw KmsError(last_why);
      continue;
    }
    s.mode = chooseMode(s.connector, options.mode);
    chooseCrtc(*dev, res, &s);
    s.atomic = atomic_cap && prepareAtomic(*dev, &s);
    if (!s.atomic) {
      s.plane_id = 0;
      s.props = {};
    }
    s.device = std::move(dev);
    return s;
  }
  if (cards.size() == 1) throw KmsError(last_why);
  std::string tried;
  for (const std::string& c : cards) tried += (tried.empty() ? "" : ", ") + c;
  throw KmsError(options.connector.empty()
                     ? "no DRM card with a connected connector (tried " + tried + "; last: " + last_why + ")"
                     : "no DRM card has connector " + options.connector + " connected (tried " + tried +
                           "; last: " + last_why + ")");
}

}  // namespace folio::platform::kms
