// The reading-position file: round trips, the newer slot wins, and every way a write can be cut
// (a power cut at each byte, a zero-filled or bit-flipped slot, a crash between any two system
// calls) leaves the old or the new position, or none with one warning. Failures are injected
// through the FileOps seam on top of the real system calls in a scratch directory.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "platform/linux/position_file.h"

namespace {

namespace fs = std::filesystem;
using folio::platform::FileOps;
using folio::platform::kPositionFileBytes;
using folio::platform::kPositionSlotOffsets;
using folio::platform::kSaveAttempts;
using folio::platform::PositionFile;
using folio::platform::positionFilePath;
using folio::reader::BookIdentity;
using folio::reader::bookIdentity;
using folio::reader::kPositionRecordBytes;

const BookIdentity kBook = bookIdentity("[book]\nleaves = 24\n", 48);
const BookIdentity kOtherBook = bookIdentity("[book]\nleaves = 30\n", 60);

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// A scratch directory per test, removed afterwards.
class PositionFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "folio-posfile-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name = "book-0123456789abcdef.pos") const {
    return dir_ + "/" + name;
  }
  // A PositionFile whose warnings land in warnings_.
  PositionFile make(const std::string& path, FileOps* ops = nullptr, BookIdentity book = kBook) {
    return PositionFile(path, book, [this](const std::string& w) { warnings_.push_back(w); }, ops);
  }
  std::optional<int> loadLeaf(const std::string& path, BookIdentity book = kBook) {
    auto p = make(path, nullptr, book).load();
    return p ? std::optional<int>(p->left_leaves) : std::nullopt;
  }
  std::string dir_;
  std::vector<std::string> warnings_;
};

// Real system calls, with faults on request: a countdown to a crash (every call after it fails
// with EIO, as after a power cut), a byte budget after which a write is cut, injected errors for
// the next calls of one kind, and a log of the calls made.
class FaultyOps : public FileOps {
 public:
  int open(const char* path, int flags, unsigned mode) override {
    const char* kind = (flags & O_CREAT) ? "open-create" : (flags & O_ACCMODE) != O_RDONLY ? "open-write" : "open-read";
    if (const int e = before(kind)) return e;
    if ((flags & O_CREAT) && create_error) return take(create_error);
    return FileOps::open(path, flags, mode);
  }
  long pread(int fd, void* buf, std::size_t n, std::int64_t off) override {
    return FileOps::pread(fd, buf, n, off);  // reading is never where a cut happens
  }
  long pwrite(int fd, const void* buf, std::size_t n, std::int64_t off) override {
    if (const int e = before("pwrite@" + std::to_string(off))) return e;
    if (pwrite_error) return take(pwrite_error);
    if (max_chunk > 0 && n > max_chunk) n = max_chunk;
    if (byte_budget >= 0) {
      if (std::int64_t(n) > byte_budget) {
        n = std::size_t(byte_budget);
        if (n > 0) FileOps::pwrite(fd, buf, n, off);
        dead = true;  // the power is gone mid-write
        return -EIO;
      }
      byte_budget -= std::int64_t(n);
    }
    return FileOps::pwrite(fd, buf, n, off);
  }
  int fsync(int fd) override {
    if (const int e = before("fsync")) return e;
    if (fsync_error) return take(fsync_error);
    return FileOps::fsync(fd);
  }
  int fdatasync(int fd) override {
    if (const int e = before("fdatasync")) return e;
    if (fsync_error) return take(fsync_error);
    return FileOps::fdatasync(fd);
  }
  int close(int fd) override {
    FileOps::close(fd);  // always release the fd, even "after the power cut"
    return dead ? -EIO : 0;
  }
  int rename(const char* from, const char* to) override {
    if (const int e = before("rename")) return e;
    return FileOps::rename(from, to);
  }
  int unlink(const char* path) override {
    if (dead) return -EIO;
    return FileOps::unlink(path);
  }
  int mkdir(const char* path, unsigned mode) override {
    if (dead) return -EIO;
    return FileOps::mkdir(path, mode);
  }

  int crash_after = -1;         // calls (open, pwrite, fsync, fdatasync, rename) before the cut
  std::int64_t byte_budget = -1;  // bytes pwrite may still write before the cut; -1 unlimited
  std::size_t max_chunk = 0;    // short writes: at most this many bytes a call (0 = all)
  int pwrite_error = 0, fsync_error = 0, create_error = 0;  // -errno for the next `repeat` calls
  int repeat = 1;
  bool dead = false;
  std::vector<std::string> calls;

 private:
  int before(const std::string& what) {
    if (dead) return -EIO;
    calls.push_back(what);
    if (crash_after >= 0 && int(calls.size()) > crash_after) {
      dead = true;
      return -EIO;
    }
    return 0;
  }
  int take(int& error) {
    const int e = error;
    if (--repeat <= 0) error = 0;
    return e;
  }
};

int count(const std::vector<std::string>& calls, const std::string& prefix) {
  int n = 0;
  for (const auto& c : calls) n += c.rfind(prefix, 0) == 0;
  return n;
}

// ---- round trips and slots -------------------------------------------------------------------

TEST_F(PositionFileTest, MissingFileIsNoPositionWithoutWarning) {
  EXPECT_FALSE(make(file()).load().has_value());
  EXPECT_TRUE(warnings_.empty());
}

TEST_F(PositionFileTest, SaveThenLoadRoundTrips) {
  auto pf = make(file());
  ASSERT_TRUE(pf.save(13));
  EXPECT_EQ(loadLeaf(file()), 13);
  EXPECT_EQ(fs::file_size(file()), kPositionFileBytes);
  EXPECT_FALSE(fs::exists(file() + ".tmp"));
  // Slot 0 holds exactly the encoded record, little-endian, and the rest of the file is zero.
  const auto bytes = readBytes(file());
  std::uint8_t rec[kPositionRecordBytes];
  folio::reader::encodePosition(kBook, {1, 13}, rec);
  EXPECT_EQ(std::memcmp(bytes.data(), rec, sizeof rec), 0);
  for (std::size_t i = kPositionRecordBytes; i < bytes.size(); ++i) ASSERT_EQ(bytes[i], 0) << i;
  EXPECT_TRUE(warnings_.empty());
}

TEST_F(PositionFileTest, SavesAlternateSlotsAndTheNewestWins) {
  auto pf = make(file());
  for (int leaf = 1; leaf <= 7; ++leaf) {
    ASSERT_TRUE(pf.save(leaf));
    EXPECT_EQ(loadLeaf(file()), leaf);
    const auto bytes = readBytes(file());
    ASSERT_EQ(bytes.size(), kPositionFileBytes);
    // Both slots valid after the second save: the older one holds the previous leaf.
    if (leaf >= 2) {
      folio::reader::ReadingPosition a{}, b{};
      ASSERT_EQ(decodePosition(bytes.data(), kPositionRecordBytes, kBook, a),
                folio::reader::RecordStatus::Ok);
      ASSERT_EQ(decodePosition(bytes.data() + kPositionSlotOffsets[1], kPositionRecordBytes, kBook, b),
                folio::reader::RecordStatus::Ok);
      EXPECT_EQ(std::max(a.left_leaves, b.left_leaves), leaf);
      EXPECT_EQ(std::min(a.left_leaves, b.left_leaves), leaf - 1);
      EXPECT_EQ(std::max(a.sequence, b.sequence), std::uint32_t(leaf));
    }
  }
  // A second PositionFile (a restart) that saves without loading first continues the sequence
  // and overwrites the older slot.
  auto restarted = make(file());
  ASSERT_TRUE(restarted.save(20));
  EXPECT_EQ(loadLeaf(file()), 20);
  auto loaded = make(file());
  ASSERT_TRUE(loaded.load().has_value());
  ASSERT_TRUE(loaded.save(21));
  auto p = make(file()).load();
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->left_leaves, 21);
  EXPECT_EQ(p->sequence, 9u);
  EXPECT_TRUE(warnings_.empty());
}

TEST_F(PositionFileTest, HigherSequenceWinsWhicheverSlotItIsIn) {
  auto craft = [&](std::uint32_t s0, int l0, std::uint32_t s1, int l1) {
    std::vector<std::uint8_t> bytes(kPositionFileBytes, 0);
    folio::reader::encodePosition(kBook, {s0, l0},
        *reinterpret_cast<std::uint8_t(*)[kPositionRecordBytes]>(bytes.data()));
    folio::reader::encodePosition(kBook, {s1, l1},
        *reinterpret_cast<std::uint8_t(*)[kPositionRecordBytes]>(bytes.data() + kPositionSlotOffsets[1]));
    writeBytes(file(), bytes);
    return loadLeaf(file());
  };
  EXPECT_EQ(craft(7, 3, 8, 4), 4);
  EXPECT_EQ(craft(8, 3, 7, 4), 3);
  EXPECT_EQ(craft(0xffffffffu, 3, 0, 4), 4);  // the counter wrapped
  EXPECT_EQ(craft(0, 3, 0xffffffffu, 4), 3);
  // After the wrap the next save goes to the older slot (slot 0 here) with sequence 1.
  craft(0xffffffffu, 3, 0, 4);
  auto pf = make(file());
  ASSERT_TRUE(pf.save(5));
  auto p = make(file()).load();
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->left_leaves, 5);
  EXPECT_EQ(p->sequence, 1u);
  EXPECT_TRUE(warnings_.empty());
}

TEST_F(PositionFileTest, ASingleRecordFileStillReadsAndIsRebuiltOnSave) {
  std::uint8_t rec[kPositionRecordBytes];
  folio::reader::encodePosition(kBook, {4, 9}, rec);
  writeBytes(file(), std::vector<std::uint8_t>(rec, rec + sizeof rec));
  EXPECT_EQ(loadLeaf(file()), 9);
  auto pf = make(file());
  ASSERT_TRUE(pf.save(10));
  EXPECT_EQ(fs::file_size(file()), kPositionFileBytes);
  auto p = make(file()).load();
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->left_leaves, 10);
  EXPECT_EQ(p->sequence, 5u);
}

// ---- what load() says about bad files ---------------------------------------------------------

TEST_F(PositionFileTest, BadFilesGiveNoPositionAndOneWarningNamingTheFile) {
  struct Case {
    const char* name;
    std::vector<std::uint8_t> bytes;
    const char* expect;
  };
  std::vector<std::uint8_t> foreign(kPositionFileBytes, 0), corrupt(kPositionFileBytes, 0);
  folio::reader::encodePosition(kOtherBook, {3, 2},
      *reinterpret_cast<std::uint8_t(*)[kPositionRecordBytes]>(foreign.data()));
  folio::reader::encodePosition(kBook, {3, 2},
      *reinterpret_cast<std::uint8_t(*)[kPositionRecordBytes]>(corrupt.data()));
  corrupt[13] ^= 0x10;
  const std::vector<Case> cases = {
      {"empty", {}, "empty"},
      {"truncated", std::vector<std::uint8_t>(foreign.begin(), foreign.begin() + 17), "truncated (17 bytes)"},
      {"zero", std::vector<std::uint8_t>(kPositionFileBytes, 0), "zero-filled"},
      {"zero-short", std::vector<std::uint8_t>(512, 0), "zero-filled"},
      {"foreign", foreign, "another book"},
      {"corrupt", corrupt, "corrupt"},
      {"text", std::vector<std::uint8_t>(100, 'x'), "corrupt"},
  };
  for (const Case& c : cases) {
    warnings_.clear();
    const std::string path = file(std::string(c.name) + ".pos");
    writeBytes(path, c.bytes);
    EXPECT_FALSE(make(path).load().has_value()) << c.name;
    ASSERT_EQ(warnings_.size(), 1u) << c.name;
    EXPECT_NE(warnings_[0].find(path), std::string::npos) << warnings_[0];
    EXPECT_NE(warnings_[0].find(c.expect), std::string::npos) << c.name << ": " << warnings_[0];
    // And a save over it works and reads back.
    auto pf = make(path);
    pf.load();
    ASSERT_TRUE(pf.save(6)) << c.name;
    EXPECT_EQ(loadLeaf(path), 6) << c.name;
  }
}

TEST_F(PositionFileTest, AnotherBooksFileIsForeign) {
  auto pf = make(file(), nullptr, kOtherBook);
  ASSERT_TRUE(pf.save(4));
  EXPECT_EQ(loadLeaf(file(), kOtherBook), 4);
  warnings_.clear();
  EXPECT_FALSE(loadLeaf(file(), kBook).has_value());
  ASSERT_EQ(warnings_.size(), 1u);
  EXPECT_NE(warnings_[0].find("another book"), std::string::npos) << warnings_[0];
}

TEST_F(PositionFileTest, ADirectoryWhereTheFileShouldBe) {
  fs::create_directory(file());
  auto pf = make(file());
  EXPECT_FALSE(pf.load().has_value());
  ASSERT_EQ(warnings_.size(), 1u);
  EXPECT_NE(warnings_[0].find(file()), std::string::npos) << warnings_[0];
  warnings_.clear();
  EXPECT_FALSE(pf.save(3));
  ASSERT_EQ(warnings_.size(), 1u);
  EXPECT_NE(warnings_[0].find(file()), std::string::npos) << warnings_[0];
  EXPECT_NE(warnings_[0].find("directory"), std::string::npos) << warnings_[0];
  EXPECT_TRUE(fs::is_directory(file()));
}

TEST_F(PositionFileTest, UnwritableDirectoryWarnsAndDoesNotCrash) {
  // A regular file where a directory should be: fails for root too.
  writeBytes(dir_ + "/plain", {1, 2, 3});
  const std::string under_file = dir_ + "/plain/sub/book.pos";
  auto pf = make(under_file);
  EXPECT_FALSE(pf.load().has_value());  // ENOTDIR: warned (the file cannot exist there)
  warnings_.clear();
  EXPECT_FALSE(pf.save(3));
  ASSERT_EQ(warnings_.size(), 1u);
  EXPECT_NE(warnings_[0].find(under_file), std::string::npos) << warnings_[0];
  EXPECT_NE(warnings_[0].find("plain/sub"), std::string::npos) << warnings_[0];

  // Permission denied when creating the file (injected: these tests may run as root).
  warnings_.clear();
  FaultyOps ops;
  ops.create_error = -EACCES;
  ops.repeat = 100;
  auto denied = make(file(), &ops);
  EXPECT_FALSE(denied.save(3));
  ASSERT_EQ(warnings_.size(), 1u);
  EXPECT_NE(warnings_[0].find("Permission denied"), std::string::npos) << warnings_[0];
  EXPECT_EQ(count(ops.calls, "open-create"), 1);  // not retried
  EXPECT_FALSE(fs::exists(file()));

  // And for real when not root: a read-only directory.
  if (::geteuid() != 0) {
    const std::string ro = dir_ + "/ro";
    fs::create_directory(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    warnings_.clear();
    auto real = make(ro + "/book.pos");
    EXPECT_FALSE(real.save(3));
    EXPECT_EQ(warnings_.size(), 1u);
  }
}

TEST_F(PositionFileTest, MissingDirectoriesAreCreatedPrivate) {
  const ::mode_t old = ::umask(022);
  const std::string nested = dir_ + "/a/b/c/book.pos";
  auto pf = make(nested);
  ASSERT_TRUE(pf.save(2));
  ::umask(old);
  EXPECT_EQ(loadLeaf(nested), 2);
  for (const char* d : {"/a", "/a/b", "/a/b/c"})
    EXPECT_EQ(fs::status(dir_ + d).permissions() & fs::perms::all, fs::perms::owner_all) << d;
}

// ---- injected failures -------------------------------------------------------------------------

TEST_F(PositionFileTest, ShortWritesAreContinued) {
  FaultyOps ops;
  ops.max_chunk = 5;
  auto pf = make(file(), &ops);
  ASSERT_TRUE(pf.save(8));   // creation: 4128 bytes, 5 at a time
  ASSERT_TRUE(pf.save(9));   // in place: 32 bytes, 5 at a time
  EXPECT_EQ(loadLeaf(file()), 9);
  EXPECT_GE(count(ops.calls, "pwrite@4096"), 1);
  EXPECT_TRUE(warnings_.empty());
}

TEST_F(PositionFileTest, FsyncErrorRewritesTheWholeRecord) {
  auto first = make(file());
  ASSERT_TRUE(first.save(4));  // slot 0
  FaultyOps ops;
  ops.fsync_error = -EIO;
  auto pf = make(file(), &ops);
  ASSERT_TRUE(pf.save(5));  // slot 1: EIO on the first fdatasync, then rewritten
  EXPECT_EQ(loadLeaf(file()), 5);
  // write, fdatasync (EIO), write again, fdatasync: never two syncs in a row.
  std::vector<std::string> seq;
  for (const auto& c : ops.calls)
    if (c.rfind("open", 0) != 0) seq.push_back(c);
  EXPECT_EQ(seq, (std::vector<std::string>{"pwrite@4096", "fdatasync", "pwrite@4096", "fdatasync"}));
  EXPECT_TRUE(warnings_.empty());
}

TEST_F(PositionFileTest, FsyncErrorOnCreationRewritesTheWholeFile) {
  FaultyOps ops;
  ops.fsync_error = -EIO;
  auto pf = make(file(), &ops);
  ASSERT_TRUE(pf.save(4));
  EXPECT_EQ(loadLeaf(file()), 4);
  EXPECT_EQ(count(ops.calls, "fsync"), 3);  // temp (EIO), temp again, directory
  EXPECT_EQ(count(ops.calls, "rename"), 1);
  for (std::size_t i = 1; i < ops.calls.size(); ++i)
    EXPECT_FALSE(ops.calls[i] == "fsync" && ops.calls[i - 1] == "fsync" && i + 1 < ops.calls.size())
        << "fsync retried alone at call " << i;
  EXPECT_TRUE(warnings_.empty());
}

TEST_F(PositionFileTest, PersistentFsyncErrorGivesUpKeepsTheOldSlotAndRetriesThatSlotNext) {
  auto first = make(file());
  ASSERT_TRUE(first.save(4));  // slot 0
  ASSERT_TRUE(first.save(5));  // slot 1
  FaultyOps ops;
  ops.fsync_error = -EIO;
  ops.repeat = 1000;
  auto pf = make(file(), &ops);
  ASSERT_TRUE(pf.load().has_value());
  EXPECT_FALSE(pf.save(6));  // targets slot 0 (the older); fails kSaveAttempts times
  EXPECT_EQ(count(ops.calls, "pwrite@0"), kSaveAttempts);
  EXPECT_EQ(count(ops.calls, "fdatasync"), kSaveAttempts);
  EXPECT_EQ(count(ops.calls, "pwrite@4096"), 0);  // slot 1 (leaf 5) never touched
  ASSERT_EQ(warnings_.size(), 1u);
  EXPECT_NE(warnings_[0].find(file()), std::string::npos);
  EXPECT_NE(warnings_[0].find("Input/output error"), std::string::npos) << warnings_[0];
  // The same failure again: no second warning.
  EXPECT_FALSE(pf.save(7));
  EXPECT_EQ(warnings_.size(), 1u);
  // The disk recovers: the next save still targets slot 0, never slot 1.
  ops.fsync_error = 0;
  ops.calls.clear();
  ASSERT_TRUE(pf.save(8));
  EXPECT_EQ(count(ops.calls, "pwrite@0"), 1);
  EXPECT_EQ(count(ops.calls, "pwrite@4096"), 0);
  auto p = make(file()).load();
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->left_leaves, 8);
  // A failure after a success warns again.
  ops.fsync_error = -EIO;
  ops.repeat = 1000;
  EXPECT_FALSE(pf.save(9));
  EXPECT_EQ(warnings_.size(), 2u);
}

TEST_F(PositionFileTest, NoSpaceFailsAtOnceAndKeepsTheOldPosition) {
  auto first = make(file());
  ASSERT_TRUE(first.save(4));
  FaultyOps ops;
  ops.pwrite_error = -ENOSPC;
  ops.repeat = 1000;
  auto pf = make(file(), &ops);
  EXPECT_FALSE(pf.save(5));
  EXPECT_EQ(count(ops.calls, "pwrite"), 1);  // not retried
  ASSERT_EQ(warnings_.size(), 1u);
  EXPECT_NE(warnings_[0].find("No space left on device"), std::string::npos) << warnings_[0];
  EXPECT_EQ(loadLeaf(file()), 4);

  // No space while creating: no file, no temp file left behind.
  warnings_.clear();
  const std::string fresh = file("fresh.pos");
  FaultyOps full;
  full.pwrite_error = -ENOSPC;
  full.repeat = 1000;
  auto pf2 = make(fresh, &full);
  EXPECT_FALSE(pf2.save(5));
  EXPECT_EQ(warnings_.size(), 1u);
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_FALSE(fs::exists(fresh + ".tmp"));
}

// ---- torn writes -----------------------------------------------------------------------------

// The file holds A (leaf 10, newest) and an older record (leaf 9) unless `one_slot`; saving B
// (leaf 11) is cut after `budget` bytes. Whatever happens, a fresh load gives A or B.
class TornWrite : public PositionFileTest {
 protected:
  void prepare(bool one_slot) {
    fs::remove(file());
    auto pf = make(file());
    if (!one_slot) {
      ASSERT_TRUE(pf.save(9));
    }
    ASSERT_TRUE(pf.save(10));
  }
};

TEST_F(TornWrite, CutAtEveryByteOfAnInPlaceSave) {
  for (bool one_slot : {true, false}) {
    for (int budget = 0; budget <= int(kPositionRecordBytes); ++budget) {
      prepare(one_slot);
      FaultyOps ops;
      ops.byte_budget = budget;
      auto pf = make(file(), &ops);
      const bool saved = pf.save(11);
      warnings_.clear();
      const auto leaf = loadLeaf(file());
      ASSERT_TRUE(leaf.has_value()) << "budget " << budget;
      EXPECT_EQ(*leaf, budget < int(kPositionRecordBytes) ? 10 : 11) << "budget " << budget;
      EXPECT_EQ(saved, budget == int(kPositionRecordBytes));  // else cut before fdatasync
      EXPECT_TRUE(warnings_.empty()) << warnings_[0];
    }
  }
}

TEST_F(TornWrite, ZeroFilledOrBitFlippedNewSlotReadsAsTheOldPosition) {
  prepare(false);
  auto pf = make(file());
  ASSERT_TRUE(pf.save(11));  // B lands in slot 0 (the older one)
  const auto with_b = readBytes(file());
  // Zero-filled B slot (allocated, never written), and a whole 512-byte sector of zeros.
  for (std::size_t n : {kPositionRecordBytes, std::size_t(512)}) {
    auto bytes = with_b;
    std::fill(bytes.begin(), bytes.begin() + long(n), 0);
    writeBytes(file(), bytes);
    EXPECT_EQ(loadLeaf(file()), 10) << n;
  }
  // Every single bit of B flipped.
  for (std::size_t bit = 0; bit < kPositionRecordBytes * 8; ++bit) {
    auto bytes = with_b;
    bytes[bit / 8] ^= std::uint8_t(1u << (bit % 8));
    writeBytes(file(), bytes);
    ASSERT_EQ(loadLeaf(file()), 10) << "bit " << bit;
  }
  // Both slots damaged: no position, one warning.
  auto bytes = with_b;
  bytes[3] ^= 1;
  bytes[kPositionSlotOffsets[1] + 20] ^= 4;
  writeBytes(file(), bytes);
  warnings_.clear();
  EXPECT_FALSE(loadLeaf(file()).has_value());
  EXPECT_EQ(warnings_.size(), 1u);
}

TEST_F(TornWrite, CutAtEveryByteWhileCreatingTheFile) {
  // No file yet (or one too short to hold two slots, holding A): the temp file is cut.
  for (bool had_short_file : {false, true}) {
    for (int budget = 0; budget <= int(kPositionFileBytes); budget += (budget < 64 ? 1 : 97)) {
      fs::remove(file());
      fs::remove(file() + ".tmp");
      if (had_short_file) {
        std::uint8_t rec[kPositionRecordBytes];
        folio::reader::encodePosition(kBook, {3, 10}, rec);
        writeBytes(file(), std::vector<std::uint8_t>(rec, rec + sizeof rec));
      }
      FaultyOps ops;
      ops.byte_budget = budget;
      auto pf = make(file(), &ops);
      EXPECT_FALSE(pf.save(11));
      warnings_.clear();
      const auto leaf = loadLeaf(file());
      if (had_short_file) {
        EXPECT_EQ(leaf, 10) << budget;
      } else {
        EXPECT_FALSE(leaf.has_value()) << budget;
      }
      EXPECT_TRUE(warnings_.empty());
    }
  }
}

TEST_F(TornWrite, CrashBetweenAnyTwoSystemCalls) {
  // Crash before the k-th mutating call of a save, for every k until a save gets through.
  for (bool creating : {true, false}) {
    bool completed = false;
    for (int k = 0; k < 40 && !completed; ++k) {
      fs::remove(file());
      fs::remove(file() + ".tmp");
      if (!creating) prepare(false);
      FaultyOps ops;
      ops.crash_after = k;
      auto pf = make(file(), &ops);
      completed = pf.save(11);
      warnings_.clear();
      const auto leaf = loadLeaf(file());
      if (completed) {
        EXPECT_EQ(leaf, 11);
      } else if (creating) {
        // Before the rename: nothing; after it: B (the data was fsync'd before the rename).
        const bool renamed = count(ops.calls, "rename") > 0 && ops.calls.back() != "rename";
        if (renamed) {
          EXPECT_EQ(leaf, 11) << k;
        } else {
          EXPECT_FALSE(leaf.has_value()) << k;
        }
      } else {
        ASSERT_TRUE(leaf.has_value()) << k;
        EXPECT_TRUE(*leaf == 10 || *leaf == 11) << k;
      }
      EXPECT_TRUE(warnings_.empty()) << k;
    }
    EXPECT_TRUE(completed) << (creating ? "creating" : "in place");
  }
}

// ---- the path -----------------------------------------------------------------------------------

using Vars = std::map<std::string, std::string>;

class FakeEnv {
 public:
  explicit FakeEnv(Vars vars) : vars_(std::move(vars)) {}
  std::function<const char*(const char*)> fn() const {
    return [this](const char* name) -> const char* {
      auto it = vars_.find(name);
      return it == vars_.end() ? nullptr : it->second.c_str();
    };
  }

 private:
  Vars vars_;
};

TEST(PositionFilePath, PrecedenceAndName) {
  const BookIdentity book{0x00ab00cd00ef0012ull, 48};
  const std::string name = "/sample-00ab00cd00ef0012.pos";
  const FakeEnv all(Vars{{"STATE_DIRECTORY", "/var/lib/folio:/var/lib/other"},
                     {"XDG_STATE_HOME", "/home/u/.state"}, {"HOME", "/home/u"}});
  EXPECT_EQ(positionFilePath("/usr/share/folio/sample", book, "/tmp/x.pos", all.fn()), "/tmp/x.pos");
  EXPECT_EQ(positionFilePath("/usr/share/folio/sample", book, "", all.fn()), "/var/lib/folio" + name);
  const FakeEnv xdg(Vars{{"XDG_STATE_HOME", "/home/u/.state/"}, {"HOME", "/home/u"}});
  EXPECT_EQ(positionFilePath("assets/sample/", book, "", xdg.fn()), "/home/u/.state/folio" + name);
  const FakeEnv home(Vars{{"HOME", "/home/u"}, {"XDG_STATE_HOME", "relative/ignored"},
                      {"STATE_DIRECTORY", ""}});
  EXPECT_EQ(positionFilePath("sample", book, "", home.fn()), "/home/u/.local/state/folio" + name);
  const FakeEnv root_home(Vars{{"HOME", "/"}});
  EXPECT_EQ(positionFilePath("sample", book, "", root_home.fn()), "/.local/state/folio" + name);
  const FakeEnv none(Vars{});
  try {
    positionFilePath("sample", book, "", none.fn());
    ADD_FAILURE() << "no HOME: expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--state"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("HOME"), std::string::npos) << e.what();
  }
  EXPECT_THROW(positionFilePath("sample", book, "", nullptr), std::runtime_error);
}

TEST(PositionFilePath, FolderNamesAreMadeSafe) {
  const BookIdentity book{1, 2};
  const FakeEnv env(Vars{{"STATE_DIRECTORY", "/s"}});
  EXPECT_EQ(positionFilePath("/books/A: b?\"c*|<>\\", book, "", env.fn()),
            "/s/A_ b__c_____-0000000000000001.pos");
  EXPECT_EQ(positionFilePath("/books/x\ny", book, "", env.fn()), "/s/x_y-0000000000000001.pos");
  const std::string cwd = fs::current_path().filename().string();
  EXPECT_EQ(positionFilePath(".", book, "", env.fn()), "/s/" + cwd + "-0000000000000001.pos");
  EXPECT_EQ(positionFilePath("/", book, "", env.fn()), "/s/book-0000000000000001.pos");
  const std::string longname(300, 'n');
  const std::string p = positionFilePath("/b/" + longname, book, "", env.fn());
  EXPECT_LT(fs::path(p).filename().string().size(), 128u);
  // Different books in the same folder name get different files.
  EXPECT_NE(positionFilePath("/b/s", {1, 2}, "", env.fn()), positionFilePath("/b/s", {2, 2}, "", env.fn()));
}

}  // namespace
