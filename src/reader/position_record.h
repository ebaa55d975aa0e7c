#pragma once
// The saved reading position as bytes: a small fixed-size record (magic, version, sequence
// number, the book's identity, the leaf, CRC-32) that is either wholly valid or recognisably not.
// Portable and pure: the file that holds it (power-loss-safe writes) is platform/linux's
// position_file.h.
//
// Layout: 32 bytes, every field little-endian whatever the CPU (the same file reads on aarch64,
// armhf and x86-64), no padding:
//
//   offset size field
//        0    4 magic "FPOS" (0x46 0x50 0x4f 0x53)
//        4    2 version (kPositionRecordVersion)
//        6    2 record size in bytes (32): a later, longer version is recognisably not this one
//        8    4 sequence (u32; the newer of two records is the one ahead in serial arithmetic)
//       12    4 left_leaves (i32, 0..pages)
//       16    8 book hash (u64, BookIdentity::hash)
//       24    4 book pages (i32, BookIdentity::pages)
//       28    4 CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of bytes 0..27
//
// CRC-32 detects every error of up to 3 bits and every burst up to 32 bits in 28 bytes, so a
// single flipped bit never reads as a valid record (tests/unit/reader/test_position_record.cpp
// checks all 256 of them).
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace folio::reader {

// Which book a record belongs to: a hash of the book file's bytes and the page count, so a
// record of another book, or of this book after an edit, reads as foreign.
struct BookIdentity {
  std::uint64_t hash = 0;
  std::int32_t pages = 0;
  bool operator==(const BookIdentity&) const = default;
};
// FNV-1a 64 of the book file's text, continued over the page count's 4 little-endian bytes.
// `pages` bounds a record's left_leaves (a leaf count works as well: any bound >= leaves).
BookIdentity bookIdentity(std::string_view book_file_text, int pages);

struct ReadingPosition {
  std::uint32_t sequence = 0;  // grows with every save; the newer of two records wins
  std::int32_t left_leaves = 0;  // leaves on the left block at rest (the book open there)
};

constexpr std::size_t kPositionRecordBytes = 32;
constexpr std::uint16_t kPositionRecordVersion = 1;

enum class RecordStatus {
  Ok,       // valid and of this book
  Empty,    // short or all zero bytes (a file created but never written, a zero-filled block)
  Corrupt,  // wrong magic, version, size, CRC or a leaf outside 0..pages (a torn or flipped write)
  Foreign,  // valid, but of another book (or another edition of this one)
};

void encodePosition(const BookIdentity& book, const ReadingPosition& pos,
                    std::uint8_t (&out)[kPositionRecordBytes]);
// Decodes `size` bytes (a record is valid only with exactly kPositionRecordBytes or more: extra
// bytes are ignored). Fills `pos` only for Ok.
RecordStatus decodePosition(const std::uint8_t* data, std::size_t size, const BookIdentity& book,
                            ReadingPosition& pos);
const char* describe(RecordStatus status);

// True when sequence `a` is newer than `b` (serial-number arithmetic, RFC 1982: a wrapped counter
// 0 is newer than 0xffffffff).
constexpr bool sequenceNewer(std::uint32_t a, std::uint32_t b) {
  return a != b && std::uint32_t(a - b) < 0x80000000u;
}

// CRC-32 (IEEE, reflected polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF): "123456789"
// gives 0xCBF43926.
std::uint32_t crc32(const std::uint8_t* data, std::size_t size);

}  // namespace folio::reader
