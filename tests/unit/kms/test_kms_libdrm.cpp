// The real libdrm layer on this machine's devices: error lines for a card that does not exist and
// for a file that opens but is not a KMS device (/dev/null). No DRM card is needed.
#include <gtest/gtest.h>

#include <string>

#include "kms/drm_device.h"
#include "kms/kms_display.h"

namespace folio::test {
namespace {

std::string openError(const platform::KmsOptions& o) {
  try {
    platform::openKmsDisplay(o);
  } catch (const platform::KmsError& e) {
    return e.what();
  }
  return "";
}

TEST(KmsLibdrm, MissingCardIsAClearError) {
  platform::KmsOptions o;
  o.card = "/nonexistent/dri/card0";
  EXPECT_EQ(openError(o), "/nonexistent/dri/card0: cannot open DRM card: No such file or directory");
}

TEST(KmsLibdrm, NonKmsDeviceIsAClearError) {
  platform::KmsOptions o;
  o.card = "/dev/null";
  EXPECT_EQ(openError(o), "/dev/null: not a KMS device (no mode-setting resources)");
}

TEST(KmsLibdrm, CardListIsSortedByNumber) {
  // Whatever this machine has (often nothing): only /dev/dri/cardN names, N ascending.
  const auto cards = platform::kms::makeLibdrmSystem()->cards();
  int prev = -1;
  for (const std::string& c : cards) {
    ASSERT_EQ(c.rfind("/dev/dri/card", 0), 0u) << c;
    const int n = std::stoi(c.substr(13));
    EXPECT_GT(n, prev);
    prev = n;
  }
  if (cards.empty()) {
    EXPECT_EQ(openError({}), "no DRM card in /dev/dri (is a KMS driver loaded?)");
  }
}

}  // namespace
}  // namespace folio::test
