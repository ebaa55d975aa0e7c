// Image files: round trips, headers, broken files, and resampling against hand-computed values.
#include <gtest/gtest.h>

#include <cstdio>
// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "image/image.h"
#include "image/pnm.h"

namespace folio {
namespace {

namespace fs = std::filesystem;

class ImageFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("folio_test_image_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

Image pattern(int w, int h, int c) {
  Image img{w, h, c, std::vector<std::uint8_t>(std::size_t(w) * h * c)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int ch = 0; ch < c; ++ch) {
        img.pixels[(std::size_t(y) * w + x) * c + ch] = std::uint8_t((x * 7 + y * 13 + ch * 50) % 256);
      }
    }
  }
  return img;
}

std::vector<char> bytesOf(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& p, const std::vector<char>& b) {
  std::ofstream out(p, std::ios::binary);
  out.write(b.data(), std::streamsize(b.size()));
}

// A baseline JPEG through libjpeg's own compressor (default error handler: tests only).
void writeJpeg(const std::string& p, const Image& img, int quality) {
  jpeg_compress_struct cinfo;
  jpeg_error_mgr err;
  cinfo.err = jpeg_std_error(&err);
  jpeg_create_compress(&cinfo);
  std::FILE* f = std::fopen(p.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  jpeg_stdio_dest(&cinfo, f);
  cinfo.image_width = JDIMENSION(img.width);
  cinfo.image_height = JDIMENSION(img.height);
  cinfo.input_components = img.channels;
  cinfo.in_color_space = img.channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(&img.pixels[std::size_t(cinfo.next_scanline) * img.width *
                                                     img.channels]);
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  std::fclose(f);
}

// f() must throw an InputError whose message starts with "<file>: " and contains part.
template <class F>
void expectInputError(F&& f, const std::string& file, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError for " << file;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(file + ": ", 0), 0u) << msg;
    EXPECT_EQ(e.file(), file);
    EXPECT_NE(msg.find(part), std::string::npos) << msg << "\n  missing: " << part;
  }
}

// CRC-32 of PNG chunks (ISO 3309), bit by bit: for patching a header in a test.
std::uint32_t crc32(const char* data, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= std::uint8_t(data[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

void putBe32(char* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = char(v >> (24 - 8 * i));
}

// A PNG built by hand (a stored, uncompressed zlib stream), for formats writePng never makes.
std::vector<char> handMadePng(int w, int h, int depth, int color_type, const std::vector<std::uint8_t>& rows,
                              const std::string& extra_chunk_type = "", const std::vector<std::uint8_t>& extra = {}) {
  std::vector<char> out = {char(0x89), 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  auto chunk = [&](const std::string& type, const std::vector<std::uint8_t>& data) {
    char len[4];
    putBe32(len, std::uint32_t(data.size()));
    out.insert(out.end(), len, len + 4);
    std::vector<char> body(type.begin(), type.end());
    body.insert(body.end(), data.begin(), data.end());
    out.insert(out.end(), body.begin(), body.end());
    char crc[4];
    putBe32(crc, crc32(body.data(), body.size()));
    out.insert(out.end(), crc, crc + 4);
  };
  std::vector<std::uint8_t> ihdr(13, 0);
  char tmp[4];
  putBe32(tmp, std::uint32_t(w));
  std::copy(tmp, tmp + 4, ihdr.begin());
  putBe32(tmp, std::uint32_t(h));
  std::copy(tmp, tmp + 4, ihdr.begin() + 4);
  ihdr[8] = std::uint8_t(depth);
  ihdr[9] = std::uint8_t(color_type);
  chunk("IHDR", ihdr);
  if (!extra_chunk_type.empty()) chunk(extra_chunk_type, extra);
  // zlib: header, one stored block (rows < 64 KiB here), Adler-32 of the data.
  std::vector<std::uint8_t> z = {0x78, 0x01, 0x01, std::uint8_t(rows.size() & 0xff), std::uint8_t(rows.size() >> 8),
                                 std::uint8_t(~rows.size() & 0xff), std::uint8_t((~rows.size() >> 8) & 0xff)};
  z.insert(z.end(), rows.begin(), rows.end());
  std::uint32_t a = 1, b = 0;
  for (std::uint8_t v : rows) a = (a + v) % 65521, b = (b + a) % 65521;
  for (int i = 0; i < 4; ++i) z.push_back(std::uint8_t(((b << 16) | a) >> (24 - 8 * i)));
  chunk("IDAT", z);
  chunk("IEND", {});
  return out;
}

TEST_F(ImageFiles, SixteenBitPngsKeepTheirLevelsWithOrWithoutGammaChunks) {
  // One row, filter 0: gray 0, 32768, 49152, 65535 (big-endian 16-bit).
  const std::vector<std::uint8_t> gray = {0, 0x00, 0x00, 0x80, 0x00, 0xc0, 0x00, 0xff, 0xff};
  for (const std::string& extra : {std::string(), std::string("sRGB")}) {
    SCOPED_TRACE(extra.empty() ? "no gamma chunk" : extra);
    const std::string p = path("g16" + extra + ".png");
    writeBytes(p, handMadePng(4, 1, 16, 0, gray, extra, extra.empty() ? std::vector<std::uint8_t>{} : std::vector<std::uint8_t>{0}));
    const Image img = loadImage(p);
    ASSERT_EQ(img.channels, 1);
    ASSERT_EQ(img.pixels.size(), 4u);
    EXPECT_EQ(img.pixels[0], 0);
    EXPECT_NEAR(img.pixels[1], 32768 * 255.0 / 65535, 1.0);
    EXPECT_NEAR(img.pixels[2], 49152 * 255.0 / 65535, 1.0);
    EXPECT_EQ(img.pixels[3], 255);
  }
  // RGBA 16-bit, half transparent: colour is not premultiplied on the way out.
  const std::vector<std::uint8_t> rgba = {0, 0xff, 0xff, 0x80, 0x00, 0x00, 0x00, 0x80, 0x00};
  const std::string p = path("rgba16.png");
  writeBytes(p, handMadePng(1, 1, 16, 6, rgba));
  const Image img = loadImage(p);
  ASSERT_EQ(img.channels, 4);
  EXPECT_NEAR(img.pixels[0], 255, 1.0);
  EXPECT_NEAR(img.pixels[1], 128, 1.0);
  EXPECT_EQ(img.pixels[2], 0);
  EXPECT_NEAR(img.pixels[3], 128, 1.0);
}

TEST_F(ImageFiles, PngRoundTripsEveryChannelCount) {
  for (int c : {1, 3, 4}) {
    const Image img = pattern(37, 23, c);
    const std::string p = path("rt" + std::to_string(c) + ".png");
    writePng(p, img);
    const ImageInfo info = probeImage(p);
    EXPECT_EQ(info.width, 37);
    EXPECT_EQ(info.height, 23);
    EXPECT_EQ(info.channels, c);
    const Image back = loadImage(p);
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    ASSERT_EQ(back.channels, c);
    EXPECT_EQ(back.pixels, img.pixels) << c << " channels";
  }
}

TEST_F(ImageFiles, JpegLoadsCloseToWhatWasWritten) {
  for (int c : {1, 3}) {
    // Smooth content, so quality 95 keeps every pixel within a few levels.
    Image img{40, 24, c, std::vector<std::uint8_t>(std::size_t(40) * 24 * c)};
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 40; ++x)
        for (int ch = 0; ch < c; ++ch) img.pixels[(std::size_t(y) * 40 + x) * c + ch] = std::uint8_t(40 + 4 * x + ch * 20);
    std::string name = "g";  // built up, not "g" + std::string&&: GCC 12 bug 105329 (-Wrestrict)
    name += std::to_string(c) + ".jpg";
    const std::string p = path(name);
    writeJpeg(p, img, 95);
    const ImageInfo info = probeImage(p);
    EXPECT_EQ(info.width, 40);
    EXPECT_EQ(info.height, 24);
    EXPECT_EQ(info.channels, c);
    const Image back = loadImage(p);
    ASSERT_EQ(back.width, 40);
    ASSERT_EQ(back.height, 24);
    ASSERT_EQ(back.channels, c);
    int worst = 0;
    for (std::size_t i = 0; i < img.pixels.size(); ++i) {
      worst = std::max(worst, std::abs(int(back.pixels[i]) - int(img.pixels[i])));
    }
    EXPECT_LE(worst, 8) << c << " channels";
  }
}

TEST_F(ImageFiles, SignatureNotNameDecidesTheFormat) {
  const Image img = pattern(8, 8, 1);
  writePng(path("really_png.jpg"), img);
  EXPECT_EQ(loadImage(path("really_png.jpg")).pixels, img.pixels);
}

TEST_F(ImageFiles, TruncatedPngIsAnInputErrorNamingTheFile) {
  const std::string p = path("whole.png"), t = path("truncated.png");
  writePng(p, pattern(64, 64, 3));
  std::vector<char> b = bytesOf(p);
  ASSERT_GT(b.size(), 200u);
  b.resize(b.size() / 2);
  writeBytes(t, b);
  // The header is intact, so a probe still works; decoding fails.
  EXPECT_EQ(probeImage(t).width, 64);
  expectInputError([&] { loadImage(t); }, t, "PNG");
}

TEST_F(ImageFiles, TruncatedJpegIsAnInputErrorNamingTheFile) {
  const std::string p = path("whole.jpg"), t = path("truncated.jpg");
  writeJpeg(p, pattern(64, 64, 3), 90);
  std::vector<char> b = bytesOf(p);
  b.resize(b.size() * 2 / 3);
  writeBytes(t, b);
  EXPECT_EQ(probeImage(t).height, 64);
  expectInputError([&] { loadImage(t); }, t, "JPEG");
  // Cut inside the header: the probe fails too.
  b.resize(40);
  writeBytes(t, b);
  expectInputError([&] { probeImage(t); }, t, "JPEG");
  expectInputError([&] { loadImage(t); }, t, "JPEG");
}

TEST_F(ImageFiles, GarbageIsAnInputErrorNamingTheFile) {
  const std::string g = path("garbage.png");
  std::mt19937 rng(7);
  std::vector<char> b(3000);
  for (char& ch : b) ch = char(rng());
  b[0] = 'x';  // never a PNG or JPEG signature by chance
  writeBytes(g, b);
  expectInputError([&] { loadImage(g); }, g, "not a PNG or JPEG");
  expectInputError([&] { probeImage(g); }, g, "not a PNG or JPEG");

  // Right signatures, garbage after them.
  const char png[8] = {char(0x89), 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::copy(png, png + 8, b.begin());
  writeBytes(g, b);
  expectInputError([&] { loadImage(g); }, g, "PNG");
  expectInputError([&] { probeImage(g); }, g, "PNG");
  const std::string j = path("garbage.jpg");
  b[0] = char(0xff), b[1] = char(0xd8), b[2] = char(0xff);
  writeBytes(j, b);
  expectInputError([&] { loadImage(j); }, j, "JPEG");

  // Corrupt data inside a PNG with a good header (a flipped byte breaks the chunk CRC/zlib).
  const std::string p = path("flipped.png");
  writePng(p, pattern(64, 64, 1));
  std::vector<char> f = bytesOf(p);
  f[f.size() / 2] = char(f[f.size() / 2] ^ 0x5a);
  writeBytes(p, f);
  expectInputError([&] { loadImage(p); }, p, "PNG");
}

TEST_F(ImageFiles, MissingEmptyAndDirectoryAreInputErrors) {
  expectInputError([&] { loadImage(path("none.png")); }, path("none.png"), "cannot open");
  expectInputError([&] { probeImage(path("none.png")); }, path("none.png"), "cannot open");
  writeBytes(path("empty.png"), {});
  expectInputError([&] { loadImage(path("empty.png")); }, path("empty.png"), "empty file");
  fs::create_directories(path("sub"));
  expectInputError([&] { loadImage(path("sub")); }, path("sub"), "cannot read");
  expectInputError([&] { writePng(path("nodir/x.png"), pattern(2, 2, 1)); }, path("nodir/x.png"),
                   "cannot create");
}

TEST_F(ImageFiles, HugeClaimedSizeIsRefusedBeforeAllocating) {
  const std::string p = path("huge.png");
  writePng(p, pattern(1, 1, 1));
  std::vector<char> b = bytesOf(p);
  // IHDR: length at 8, type at 12, width at 16, height at 20, CRC over type + data at 29.
  putBe32(&b[16], 30000);
  putBe32(&b[20], 30000);
  putBe32(&b[29], crc32(&b[12], 17));
  writeBytes(p, b);
  EXPECT_EQ(probeImage(p).width, 30000);  // the header itself is valid
  expectInputError([&] { loadImage(p); }, p, "30000x30000");
}

// Binary PGM/PPM as pdftoppm writes them (pnm.h): "P6\n<w> <h>\n255\n" and the raw pixels.
std::vector<char> pnmBytes(const std::string& header, const Image& img) {
  std::vector<char> b(header.begin(), header.end());
  b.insert(b.end(), img.pixels.begin(), img.pixels.end());
  return b;
}

TEST_F(ImageFiles, PnmGrayAndRgbLoadAsWritten) {
  const Image gray = pattern(5, 3, 1), rgb = pattern(4, 6, 3);
  writeBytes(path("g.pgm"), pnmBytes("P5\n5 3\n255\n", gray));
  // Comments and any whitespace between the numbers, as Netpbm allows.
  writeBytes(path("c.ppm"), pnmBytes("P6 # made by a test\n4\t6\n# maxval next\n255 ", rgb));
  const Image g = loadPnm(path("g.pgm")), c = loadPnm(path("c.ppm"));
  EXPECT_EQ(g.width, 5);
  EXPECT_EQ(g.height, 3);
  EXPECT_EQ(g.channels, 1);
  EXPECT_EQ(g.pixels, gray.pixels);
  EXPECT_EQ(c.width, 4);
  EXPECT_EQ(c.height, 6);
  EXPECT_EQ(c.channels, 3);
  EXPECT_EQ(c.pixels, rgb.pixels);
  const ImageInfo info = probePnm(path("c.ppm"));
  EXPECT_EQ(info.width, 4);
  EXPECT_EQ(info.height, 6);
  EXPECT_EQ(info.channels, 3);
}

TEST_F(ImageFiles, BrokenPnmIsAnInputErrorNamingTheFile) {
  const Image rgb = pattern(4, 4, 3);
  std::vector<char> b = pnmBytes("P6\n4 4\n255\n", rgb);
  b.resize(b.size() - 5);
  writeBytes(path("cut.ppm"), b);
  EXPECT_EQ(probePnm(path("cut.ppm")).width, 4);  // the header is whole
  expectInputError([&] { loadPnm(path("cut.ppm")); }, path("cut.ppm"), "truncated PNM");
  writeBytes(path("wide.pgm"), pnmBytes("P5\n2 2\n65535\n", pattern(4, 2, 1)));
  expectInputError([&] { loadPnm(path("wide.pgm")); }, path("wide.pgm"), "maxval 65535");
  writeBytes(path("ascii.pgm"), pnmBytes("P2\n1 1\n255\n", pattern(1, 1, 1)));
  expectInputError([&] { probePnm(path("ascii.pgm")); }, path("ascii.pgm"), "not a binary PGM or PPM");
  writeBytes(path("nosize.ppm"), pnmBytes("P6\nx 4\n255\n", rgb));
  expectInputError([&] { loadPnm(path("nosize.ppm")); }, path("nosize.ppm"), "bad or missing width");
  writeBytes(path("huge.ppm"), pnmBytes("P6\n30000 30000\n255\n", rgb));
  expectInputError([&] { loadPnm(path("huge.ppm")); }, path("huge.ppm"), "30000x30000");
  expectInputError([&] { loadPnm(path("none.ppm")); }, path("none.ppm"), "cannot open");
}

TEST(Resize, BoxAverageOfAnEvenDownscale) {
  const Image src{4, 2, 1, {10, 20, 30, 40, 50, 60, 70, 80}};
  const Image out = resized(src, 2, 1);
  ASSERT_EQ(out.pixels.size(), 2u);
  EXPECT_EQ(out.pixels[0], (10 + 20 + 50 + 60) / 4);
  EXPECT_EQ(out.pixels[1], (30 + 40 + 70 + 80) / 4);
}

TEST(Resize, AreaWeightsOfAFractionalDownscale) {
  // 3 -> 2: output 0 covers source [0, 1.5), output 1 covers [1.5, 3).
  const Image out = resized(Image{3, 1, 1, {0, 90, 180}}, 2, 1);
  EXPECT_EQ(out.pixels[0], (0 * 1.0 + 90 * 0.5) / 1.5);    // 30
  EXPECT_EQ(out.pixels[1], (90 * 0.5 + 180 * 1.0) / 1.5);  // 150
}

TEST(Resize, BilinearUpscaleBetweenPixelCentres) {
  // 2 -> 4: output centres map to source -0.25, 0.25, 0.75, 1.25 (clamped to 0..1).
  const Image out = resized(Image{2, 1, 1, {0, 100}}, 4, 1);
  EXPECT_EQ(out.pixels, (std::vector<std::uint8_t>{0, 25, 75, 100}));
}

TEST(Resize, ChannelsStaySeparateAndConstantsStayConstant) {
  Image src{37, 23, 3, {}};
  for (int i = 0; i < 37 * 23; ++i) src.pixels.insert(src.pixels.end(), {200, 10, 77});
  for (auto [w, h] : {std::pair{11, 50}, std::pair{5, 3}, std::pair{74, 23}, std::pair{1, 1}}) {
    const Image out = resized(src, w, h);
    ASSERT_EQ(out.width, w);
    ASSERT_EQ(out.height, h);
    ASSERT_EQ(out.channels, 3);
    for (std::size_t i = 0; i < out.pixels.size(); i += 3) {
      ASSERT_EQ(out.pixels[i], 200);
      ASSERT_EQ(out.pixels[i + 1], 10);
      ASSERT_EQ(out.pixels[i + 2], 77);
    }
  }
}

TEST(Resize, IntegerDownscaleIsTheBlockMean) {
  std::mt19937 rng(3);
  Image src{64, 48, 1, std::vector<std::uint8_t>(64 * 48)};
  for (auto& p : src.pixels) p = std::uint8_t(rng());
  const Image out = resized(src, 16, 12);
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 16; ++x) {
      int sum = 0;
      for (int dy = 0; dy < 4; ++dy)
        for (int dx = 0; dx < 4; ++dx) sum += src.pixels[(y * 4 + dy) * 64 + x * 4 + dx];
      ASSERT_NEAR(out.pixels[y * 16 + x], sum / 16.0, 0.5 + 1e-3) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace folio
