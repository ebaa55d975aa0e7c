// The position record's bytes (layout in position_record.h). Pure: no OS calls, no allocation.
#include "reader/position_record.h"

#include <array>

namespace folio::reader {
namespace {

constexpr std::uint8_t kMagic[4] = {'F', 'P', 'O', 'S'};
constexpr std::size_t kCrcOffset = 28;

constexpr std::array<std::uint32_t, 256> makeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = makeCrcTable();

void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = std::uint8_t(v);
  p[1] = std::uint8_t(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = std::uint8_t(v >> (8 * i));
}
void put64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = std::uint8_t(v >> (8 * i));
}
std::uint16_t get16(const std::uint8_t* p) { return std::uint16_t(p[0] | (p[1] << 8)); }
std::uint32_t get32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
std::uint64_t get64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

BookIdentity bookIdentity(std::string_view book_file_text, int pages) {
  constexpr std::uint64_t kPrime = 0x100000001b3ull;
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (char ch : book_file_text) {
    h ^= std::uint8_t(ch);
    h *= kPrime;
  }
  const std::uint32_t p = std::uint32_t(pages);
  for (int i = 0; i < 4; ++i) {
    h ^= std::uint8_t(p >> (8 * i));
    h *= kPrime;
  }
  return {h, std::int32_t(pages)};
}

void encodePosition(const BookIdentity& book, const ReadingPosition& pos,
                    std::uint8_t (&out)[kPositionRecordBytes]) {
  for (int i = 0; i < 4; ++i) out[i] = kMagic[i];
  put16(out + 4, kPositionRecordVersion);
  put16(out + 6, std::uint16_t(kPositionRecordBytes));
  put32(out + 8, pos.sequence);
  put32(out + 12, std::uint32_t(pos.left_leaves));
  put64(out + 16, book.hash);
  put32(out + 24, std::uint32_t(book.pages));
  put32(out + kCrcOffset, crc32(out, kCrcOffset));
}

RecordStatus decodePosition(const std::uint8_t* data, std::size_t size, const BookIdentity& book,
                            ReadingPosition& pos) {
  if (data == nullptr || size < kPositionRecordBytes) return RecordStatus::Empty;
  bool all_zero = true;
  for (std::size_t i = 0; i < kPositionRecordBytes; ++i) all_zero = all_zero && data[i] == 0;
  if (all_zero) return RecordStatus::Empty;
  for (int i = 0; i < 4; ++i)
    if (data[i] != kMagic[i]) return RecordStatus::Corrupt;
  if (get16(data + 4) != kPositionRecordVersion || get16(data + 6) != kPositionRecordBytes)
    return RecordStatus::Corrupt;
  if (get32(data + kCrcOffset) != crc32(data, kCrcOffset)) return RecordStatus::Corrupt;
  const BookIdentity recorded{get64(data + 16), std::int32_t(get32(data + 24))};
  const std::int32_t left = std::int32_t(get32(data + 12));
  if (left < 0 || left > recorded.pages) return RecordStatus::Corrupt;
  if (!(recorded == book)) return RecordStatus::Foreign;
  pos.sequence = get32(data + 8);
  pos.left_leaves = left;
  return RecordStatus::Ok;
}

const char* describe(RecordStatus status) {
  switch (status) {
    case RecordStatus::Ok: return "valid";
    case RecordStatus::Empty: return "empty, truncated or zero-filled";
    case RecordStatus::Corrupt: return "corrupt (bad magic, version, CRC or leaf)";
    case RecordStatus::Foreign: return "of another book or another edition of this one";
  }
  return "unknown";
}

}  // namespace folio::reader
