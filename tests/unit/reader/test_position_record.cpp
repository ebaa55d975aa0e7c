// The position record: its bytes are fixed (little-endian, 32 bytes), a round trip keeps every
// field, and anything but the exact record of this book reads as Empty, Corrupt or Foreign.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "reader/position_record.h"

namespace {

using folio::reader::BookIdentity;
using folio::reader::bookIdentity;
using folio::reader::crc32;
using folio::reader::decodePosition;
using folio::reader::encodePosition;
using folio::reader::kPositionRecordBytes;
using folio::reader::ReadingPosition;
using folio::reader::RecordStatus;
using folio::reader::sequenceNewer;

using Record = std::uint8_t[kPositionRecordBytes];

const BookIdentity kBook = bookIdentity("[book]\nleaves = 24\n", 48);

TEST(PositionRecord, Crc32MatchesTheStandardCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
}

TEST(PositionRecord, BookIdentityDependsOnTextAndPages) {
  EXPECT_EQ(bookIdentity("abc", 10), bookIdentity("abc", 10));
  EXPECT_NE(bookIdentity("abc", 10).hash, bookIdentity("abd", 10).hash);
  EXPECT_NE(bookIdentity("abc", 10).hash, bookIdentity("abc", 11).hash);
  EXPECT_EQ(bookIdentity("abc", 10).pages, 10);
  // FNV-1a 64 of the empty string is its offset basis; then the 4 bytes of the page count 0.
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (int i = 0; i < 4; ++i) h = (h ^ 0u) * 0x100000001b3ull;
  EXPECT_EQ(bookIdentity("", 0).hash, h);
}

TEST(PositionRecord, RoundTripKeepsEveryField) {
  for (std::uint32_t seq : {0u, 1u, 77u, 0x7fffffffu, 0xffffffffu}) {
    for (int leaf : {0, 1, 12, 48}) {
      Record r;
      encodePosition(kBook, {seq, leaf}, r);
      ReadingPosition p{123, -5};
      ASSERT_EQ(decodePosition(r, sizeof r, kBook, p), RecordStatus::Ok) << seq << " " << leaf;
      EXPECT_EQ(p.sequence, seq);
      EXPECT_EQ(p.left_leaves, leaf);
    }
  }
}

TEST(PositionRecord, LayoutIsLittleEndianAndFixed) {
  const BookIdentity book{0x0102030405060708ull, 0x11223344};
  Record r;
  encodePosition(book, {0xA1B2C3D4u, 0x01020304}, r);
  const std::uint8_t head[28] = {'F', 'P', 'O', 'S', 1, 0, 32, 0,           // magic, version, size
                                 0xD4, 0xC3, 0xB2, 0xA1,                    // sequence
                                 0x04, 0x03, 0x02, 0x01,                    // left_leaves
                                 8, 7, 6, 5, 4, 3, 2, 1,                    // hash
                                 0x44, 0x33, 0x22, 0x11};                   // pages
  EXPECT_EQ(std::memcmp(r, head, 28), 0);
  const std::uint32_t crc = crc32(r, 28);
  EXPECT_EQ(r[28], std::uint8_t(crc));
  EXPECT_EQ(r[31], std::uint8_t(crc >> 24));
}

TEST(PositionRecord, ForeignBookIsForeign) {
  Record r;
  encodePosition(kBook, {3, 7}, r);
  ReadingPosition p{99, 99};
  const BookIdentity edited = bookIdentity("[book]\nleaves = 25\n", 48);
  const BookIdentity other_pages{kBook.hash, kBook.pages + 2};
  EXPECT_EQ(decodePosition(r, sizeof r, edited, p), RecordStatus::Foreign);
  EXPECT_EQ(decodePosition(r, sizeof r, other_pages, p), RecordStatus::Foreign);
  EXPECT_EQ(p.sequence, 99u);  // untouched unless Ok
  EXPECT_EQ(p.left_leaves, 99);
}

TEST(PositionRecord, EverySingleBitFlipIsDetected) {
  Record good;
  encodePosition(kBook, {41, 13}, good);
  int detected = 0;
  for (std::size_t byte = 0; byte < kPositionRecordBytes; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      Record r;
      std::memcpy(r, good, sizeof r);
      r[byte] ^= std::uint8_t(1u << bit);
      ReadingPosition p{};
      const RecordStatus s = decodePosition(r, sizeof r, kBook, p);
      EXPECT_EQ(s, RecordStatus::Corrupt) << "byte " << byte << " bit " << bit;
      detected += s != RecordStatus::Ok;
    }
  }
  EXPECT_EQ(detected, int(kPositionRecordBytes * 8));
}

TEST(PositionRecord, RecordCutAtEveryByteOffsetIsNeverValid) {
  Record good;
  encodePosition(kBook, {5, 10}, good);
  for (std::size_t cut = 0; cut < kPositionRecordBytes; ++cut) {
    ReadingPosition p{};
    // As read from a shorter file...
    EXPECT_EQ(decodePosition(good, cut, kBook, p), RecordStatus::Empty) << cut;
    // ...and as a torn write over zeros: the first `cut` bytes new, the rest zero.
    Record torn{};
    std::memcpy(torn, good, cut);
    const RecordStatus s = decodePosition(torn, sizeof torn, kBook, p);
    EXPECT_TRUE(s == (cut == 0 ? RecordStatus::Empty : RecordStatus::Corrupt)) << cut;
  }
}

TEST(PositionRecord, TornOverAnOlderRecordIsTheOldRecordOrCorrupt) {
  // A new record written over an old one and cut at byte `cut`: new head, old tail. While the
  // head written so far equals the old bytes (magic, version, size) it is the old record; from
  // the first differing byte on it is corrupt, never a mixture of the two.
  Record old_r, new_r;
  encodePosition(kBook, {5, 10}, old_r);
  encodePosition(kBook, {6, 11}, new_r);
  std::size_t first_diff = 0;
  while (old_r[first_diff] == new_r[first_diff]) ++first_diff;
  EXPECT_EQ(first_diff, 8u);  // the sequence is the first field that differs
  for (std::size_t cut = 0; cut <= kPositionRecordBytes; ++cut) {
    Record torn;
    std::memcpy(torn, old_r, sizeof torn);
    std::memcpy(torn, new_r, cut);
    ReadingPosition p{};
    const RecordStatus s = decodePosition(torn, sizeof torn, kBook, p);
    if (cut <= first_diff) {
      ASSERT_EQ(s, RecordStatus::Ok) << cut;
      EXPECT_EQ(p.left_leaves, 10) << cut;
    } else if (cut < kPositionRecordBytes) {
      EXPECT_EQ(s, RecordStatus::Corrupt) << cut;
    } else {
      ASSERT_EQ(s, RecordStatus::Ok);
      EXPECT_EQ(p.left_leaves, 11);
    }
  }
}

TEST(PositionRecord, ZeroFilledAndErasedAreNotValid) {
  Record zero{};
  ReadingPosition p{};
  EXPECT_EQ(decodePosition(zero, sizeof zero, kBook, p), RecordStatus::Empty);
  EXPECT_EQ(decodePosition(nullptr, 0, kBook, p), RecordStatus::Empty);
  Record erased;
  std::memset(erased, 0xff, sizeof erased);  // erased flash
  EXPECT_EQ(decodePosition(erased, sizeof erased, kBook, p), RecordStatus::Corrupt);
}

TEST(PositionRecord, ExtraBytesAreIgnored) {
  std::uint8_t buf[kPositionRecordBytes + 8];
  std::memset(buf, 0xAB, sizeof buf);
  Record r;
  encodePosition(kBook, {9, 2}, r);
  std::memcpy(buf, r, sizeof r);
  ReadingPosition p{};
  ASSERT_EQ(decodePosition(buf, sizeof buf, kBook, p), RecordStatus::Ok);
  EXPECT_EQ(p.left_leaves, 2);
}

TEST(PositionRecord, WrongVersionOrLeafOutOfRangeIsCorruptEvenWithAGoodCrc) {
  Record r;
  encodePosition(kBook, {1, 3}, r);
  auto reseal = [](Record& x) {
    const std::uint32_t c = crc32(x, 28);
    for (int i = 0; i < 4; ++i) x[28 + i] = std::uint8_t(c >> (8 * i));
  };
  ReadingPosition p{};
  Record v2;
  std::memcpy(v2, r, sizeof r);
  v2[4] = 2;
  reseal(v2);
  EXPECT_EQ(decodePosition(v2, sizeof v2, kBook, p), RecordStatus::Corrupt);
  Record neg;
  encodePosition(kBook, {1, -1}, neg);
  EXPECT_EQ(decodePosition(neg, sizeof neg, kBook, p), RecordStatus::Corrupt);
  Record past_end;
  encodePosition(kBook, {1, kBook.pages + 1}, past_end);
  EXPECT_EQ(decodePosition(past_end, sizeof past_end, kBook, p), RecordStatus::Corrupt);
}

TEST(PositionRecord, SequenceNewerWraps) {
  EXPECT_TRUE(sequenceNewer(2, 1));
  EXPECT_FALSE(sequenceNewer(1, 2));
  EXPECT_FALSE(sequenceNewer(5, 5));
  EXPECT_TRUE(sequenceNewer(0, 0xffffffffu));
  EXPECT_FALSE(sequenceNewer(0xffffffffu, 0));
}

TEST(PositionRecord, DescribeNamesEveryStatus) {
  for (RecordStatus s : {RecordStatus::Ok, RecordStatus::Empty, RecordStatus::Corrupt,
                         RecordStatus::Foreign})
    EXPECT_GT(std::strlen(folio::reader::describe(s)), 3u);
  EXPECT_NE(std::string(folio::reader::describe(RecordStatus::Foreign)),
            folio::reader::describe(RecordStatus::Corrupt));
}

}  // namespace
