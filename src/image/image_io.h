#pragma once
// Shared by the PNG and JPEG halves of image.cpp: reading files and the size limit.
#include <cstdint>
#include <string>
#include <vector>

#include "image/image.h"

namespace folio::image_detail {

// Larger images are refused before any pixel memory is allocated (a 20-byte header can claim
// 4 G pixels). 16384 covers a 600 dpi A3 scan; 512 MiB bounds one decoded image.
inline constexpr int kMaxSide = 16384;
inline constexpr std::uint64_t kMaxBytes = 512ull << 20;

// Throws InputError(path) unless 1 <= w, h <= kMaxSide and w*h*channels <= kMaxBytes.
void checkSize(const std::string& path, std::uint64_t w, std::uint64_t h, int channels);

// The whole file, or InputError(path) when it is missing, a directory or unreadable.
std::vector<std::uint8_t> readFile(const std::string& path);
// The same into bytes (cleared first), within its capacity when the file fits.
void readFileInto(const std::string& path, std::vector<std::uint8_t>& bytes);

// Up to n leading bytes (fewer for a short file); InputError(path) when it cannot be opened.
std::vector<std::uint8_t> readHead(const std::string& path, std::size_t n);

bool isPng(const std::vector<std::uint8_t>& head);
bool isJpeg(const std::vector<std::uint8_t>& head);

ImageInfo probePng(const std::string& path);
Image loadPng(const std::string& path, const std::vector<std::uint8_t>& bytes);
// Decodes into out (its capacity reused); wide holds a 16-bit file's pixels on the way.
void loadPngInto(const std::string& path, const std::vector<std::uint8_t>& bytes, Image& out,
                 std::vector<std::uint16_t>& wide);
ImageInfo probeJpeg(const std::string& path);
Image loadJpeg(const std::string& path, const std::vector<std::uint8_t>& bytes);
void loadJpegInto(const std::string& path, const std::vector<std::uint8_t>& bytes, Image& out);

}  // namespace folio::image_detail
