#pragma once
// The saved reading position as bytes: a small fixed-size record (magic, version, sequence
// number, the book's identity, the leaf, CRC-32) that is either wholly valid or recognisably not.
// Portable and pure: the file that holds it (power-loss-safe writes) is platform/linux's
// position_file.h.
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
// FNV-1a 64 of the book file's text, mixed with the page count.
BookIdentity bookIdentity(std::string_view book_file_text, int pages);

struct ReadingPosition {
  std::uint32_t sequence = 0;  // grows with every save; the newer of two records wins
  std::int32_t left_leaves = 0;  // leaves on the left block at rest (the book open there)
};

constexpr std::size_t kPositionRecordBytes = 32;

enum class RecordStatus {
  Ok,       // valid and of this book
  Empty,    // short or all zero bytes (a file created but never written, a zero-filled block)
  Corrupt,  // wrong magic, version or CRC (a torn or flipped write)
  Foreign,  // valid, but of another book (or another edition of this one)
};

void encodePosition(const BookIdentity& book, const ReadingPosition& pos,
                    std::uint8_t (&out)[kPositionRecordBytes]);
// Decodes `size` bytes (a record is valid only with exactly kPositionRecordBytes or more: extra
// bytes are ignored). Fills `pos` only for Ok.
RecordStatus decodePosition(const std::uint8_t* data, std::size_t size, const BookIdentity& book,
                            ReadingPosition& pos);
const char* describe(RecordStatus status);

}  // namespace folio::reader
