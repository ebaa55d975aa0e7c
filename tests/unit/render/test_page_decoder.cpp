// The decode pool alone (no GL): requests are decoded oldest first on the worker, a page is in
// flight until released, queued requests can be dropped, a full pool refuses, a failure carries
// its message, and synchronous mode decodes inside request(). The decoder is gated by the test,
// so nothing depends on timing (this file also runs under -fsanitize=thread: see the report).
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <filesystem>

#include "image/image.h"
#include "render/page_decoder.h"

namespace folio::render {
namespace {

struct Gate {
  std::mutex m;
  std::condition_variable cv;
  int allowed = 0;               // decodes that may finish
  std::vector<std::string> order;  // paths in the order they were decoded

  PageDecodeFn fn() {
    return [this](const std::string& path, int w, int h, int channels, std::uint8_t* rgb) {
      std::unique_lock<std::mutex> lock(m);
      cv.wait(lock, [this] { return allowed > 0; });
      --allowed;
      order.push_back(path);
      if (path == "bad") throw std::runtime_error("bad: not an image");
      for (int i = 0; i < w * h * channels; ++i) rgb[i] = std::uint8_t(path.size());
    };
  }
  void allow(int n) {
    {
      std::lock_guard<std::mutex> lock(m);
      allowed += n;
    }
    cv.notify_all();
  }
};

TEST(PageDecoder, WorkerDecodesOldestFirstAndHandsOver) {
  Gate gate;
  PageDecoderOptions o;
  o.buffers = 3;
  o.width = 4;
  o.height = 2;
  o.threaded = true;
  o.decode = gate.fn();
  PageDecoder d(o);
  const std::string a = "a", bb = "bb", bad = "bad", x = "x";
  EXPECT_TRUE(d.request(1, &a));
  EXPECT_TRUE(d.request(2, &bb));
  EXPECT_TRUE(d.request(3, &bad));
  EXPECT_FALSE(d.request(4, &x));  // the pool is full
  EXPECT_TRUE(d.inFlight(2));
  EXPECT_TRUE(d.working());
  FinishedDecode done[3];
  EXPECT_EQ(d.finished(done), 0);  // the gate is shut: nothing finished, nobody waited
  gate.allow(1);
  EXPECT_TRUE(d.waitForOne(60000.0));
  // Page 2 is next (the worker may have taken it: it waits at the gate); page 3 is still
  // queued behind it, so it can be dropped.
  d.cancelUnless(std::vector<int>{1, 2}, {});
  gate.allow(5);
  d.drain();
  EXPECT_FALSE(d.working());
  const int n = d.finished(done);
  ASSERT_EQ(n, 2);
  EXPECT_EQ(done[0].page, 1);
  EXPECT_TRUE(done[0].ok);
  EXPECT_EQ(d.pixels(done[0].buffer)[7], 1);  // "a": its pixels, written by the worker
  EXPECT_EQ(done[1].page, 2);
  EXPECT_FALSE(d.inFlight(3));  // dropped before it started
  for (int k = 0; k < n; ++k) d.release(done[k].buffer);
  EXPECT_FALSE(d.inFlight(1));
  // A failure carries its message.
  EXPECT_TRUE(d.request(3, &bad));
  d.drain();
  ASSERT_EQ(d.finished(done), 1);
  EXPECT_FALSE(done[0].ok);
  EXPECT_STREQ(done[0].error, "bad: not an image");
  d.release(done[0].buffer);
  EXPECT_FALSE(d.waitForOne(0.0));  // nothing in flight: returns at once
}

TEST(PageDecoder, WithoutAThreadRequestDecodes) {
  Gate gate;
  gate.allow(1);
  PageDecoderOptions o;
  o.buffers = 1;
  o.width = 2;
  o.height = 2;
  o.decode = gate.fn();
  PageDecoder d(o);
  EXPECT_FALSE(d.threaded());
  const std::string p = "abc";
  ASSERT_TRUE(d.request(7, &p));
  FinishedDecode done[1];
  ASSERT_EQ(d.finished(done), 1);
  EXPECT_EQ(done[0].page, 7);
  EXPECT_EQ(d.pixels(done[0].buffer)[0], 3);
  EXPECT_FALSE(d.working());
}

// The image decoder's gray output (GL_LUMINANCE pages): a gray image keeps its values, colour
// becomes Rec. 709 luma (white stays 255), alpha is composited over white paper.
TEST(ImageDecoder, GrayOutputIsLumaOverWhite) {
  const auto dir = std::filesystem::temp_directory_path() / "folio_decoder_gray";
  std::filesystem::create_directories(dir);
  const std::string g = (dir / "g.png").string(), c = (dir / "c.png").string(), a = (dir / "a.png").string();
  writePng(g, Image{2, 1, 1, {0, 200}});
  writePng(c, Image{4, 1, 3, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255}});
  writePng(a, Image{2, 1, 4, {0, 0, 0, 255, 0, 0, 0, 0}});  // opaque black, clear black
  const PageDecodeFn decode = imageDecoder(0, 0, 0, 0, 0);
  std::uint8_t out[4] = {};
  decode(g, 2, 1, 1, out);
  EXPECT_EQ(out[0], 0);
  EXPECT_EQ(out[1], 200);
  decode(c, 4, 1, 1, out);
  EXPECT_EQ(out[0], 54);   // 0.2126 * 255
  EXPECT_EQ(out[1], 182);  // 0.7152 * 255
  EXPECT_EQ(out[2], 18);   // 0.0722 * 255
  EXPECT_EQ(out[3], 255);
  decode(a, 2, 1, 1, out);
  EXPECT_EQ(out[0], 0);
  EXPECT_EQ(out[1], 255);
  std::uint8_t rgb[6] = {};
  decode(a, 2, 1, 3, rgb);
  EXPECT_EQ(rgb[0], 0);
  EXPECT_EQ(rgb[3], 255);
  EXPECT_EQ(rgb[5], 255);
}

}  // namespace
}  // namespace folio::render
