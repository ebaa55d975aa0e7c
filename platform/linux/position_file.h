#pragma once
// The reading position on disk, safe against a power cut at any byte: whatever is cut, a later
// load finds the old position, the new one, or none (with one warning naming the file) -- never a
// crash or a wrong book's leaf. Works where rename is atomic (ext4) and where it is not (vfat).
//
// The file (kPositionFileBytes = 4128 bytes) holds two slots, each one 32-byte record
// (reader/position_record.h): slot 0 at offset 0, slot 1 at offset 4096, the rest zero.
//  - load() reads both slots and takes the valid one of this book with the newer sequence.
//  - save() overwrites the slot that does not hold the newest valid record, in place (pwrite of
//    the 32 bytes, then fdatasync), with sequence = newest + 1. The file's size and blocks never
//    change after it was created, so an in-place save touches no filesystem metadata that finds
//    the data (on vfat: no FAT or cluster-chain update; the directory entry's mtime is the only
//    metadata written, and fdatasync does not even wait for it). A cut anywhere in that write
//    damages only the slot being written, whose CRC then fails: the other slot is the old
//    position.
//  - Why 4096 bytes apart rather than in adjacent 512-byte sectors: the slots then lie in
//    different page-cache pages and (for blocks and clusters up to 4 KiB) different filesystem
//    blocks, so writing one slot never submits the other's sectors to the device at all -- not
//    even with unchanged bytes. The only assumption left is that the device does not corrupt
//    blocks it was not asked to write (an SD card's flash translation layer may still do that on
//    a cut; the ARM-guest system test is where real power cuts are tried).
//  - The file is created (when missing, or too short to hold both slots) through a temp file in
//    the same directory: write all 4128 bytes (new record in slot 0, zeros in slot 1: real
//    zeros, not a hole, so a later slot-1 save allocates nothing), fsync, rename over the name,
//    fsync the directory. On ext4 the rename is atomic; on vfat it is not, but creation only
//    happens when there is no usable file, so the worst a cut can do is leave no position.
//  - After a failed write or fsync the whole record is written again into the same slot (never
//    the other one: it holds the last position known to be on disk), at most kSaveAttempts
//    times, never fsync retried alone (after an fsync error the kernel may have dropped the dirty
//    pages and report the next fsync as a success: PostgreSQL's "fsyncgate"). ENOSPC, EDQUOT,
//    EROFS, EACCES and the like are not retried. The next save after a failed one still targets
//    the same slot, with a sequence above anything that slot may hold.
//  - Never throws on I/O trouble, never crashes: load() gives nullopt, save() false, each with
//    one warning line ("FILE: what") through `warn`.
// Assumes one writer per file (one folio per book); nothing locks it.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "reader/position_record.h"

namespace folio::platform {

constexpr std::int64_t kPositionSlotOffsets[2] = {0, 4096};
constexpr std::size_t kPositionFileBytes = 4096 + reader::kPositionRecordBytes;
constexpr int kSaveAttempts = 3;

// Where the state file of a book lives: `state_option` (--state FILE) if given, else
// $STATE_DIRECTORY (systemd's StateDirectory=; the first of a colon-separated list), else
// $XDG_STATE_HOME/folio/ (only if absolute, as the XDG spec says), else ~/.local/state/folio/
// ($HOME); one file per book, named after the book folder and its hash
// ("<folder>-<16 hex>.pos"; characters vfat refuses and control characters become '_').
// `env` looks a variable up (nullptr or "" = unset; tests pass a fake). Throws
// std::runtime_error with a message naming the options when none of them is set.
std::string positionFilePath(const std::string& book_dir, const reader::BookIdentity& book,
                             const std::string& state_option,
                             const std::function<const char*(const char*)>& env);

// The system calls PositionFile makes, as a seam: tests override a few to inject short writes,
// EIO on fsync, ENOSPC. Each returns what the call returns on success and -errno on failure
// (errno itself is not part of the contract); EINTR is retried by the default implementation.
class FileOps {
 public:
  virtual ~FileOps() = default;
  virtual int open(const char* path, int flags, unsigned mode);  // fd
  virtual long pread(int fd, void* buf, std::size_t n, std::int64_t offset);
  virtual long pwrite(int fd, const void* buf, std::size_t n, std::int64_t offset);
  virtual int fsync(int fd);
  virtual int fdatasync(int fd);
  virtual int close(int fd);
  virtual int rename(const char* from, const char* to);
  virtual int unlink(const char* path);
  virtual int mkdir(const char* path, unsigned mode);
};
FileOps& systemFileOps();

class PositionFile {
 public:
  using Warn = std::function<void(const std::string& line)>;
  // `ops` (not owned; nullptr = the real system calls) must outlive the PositionFile.
  PositionFile(std::string path, reader::BookIdentity book, Warn warn, FileOps* ops = nullptr);

  // The saved position; nullopt when the file is missing, truncated, zero-filled, corrupt or of
  // another book (each but "missing" gives one warning naming the file and what was found).
  std::optional<reader::ReadingPosition> load();
  // Saves left_leaves durably (returns after the data and the directory entry are on disk).
  // false (with one warning) when it could not; the old position is then still readable.
  // After an fsync error the whole record is written again, never fsync retried alone.
  // Creates missing directories above the file (mode 0700). Needs no load() before it.
  // Failing saves in a row with the same warning give it once (a full card does not fill the
  // journal one line a page turn); a success re-arms it.
  bool save(int left_leaves);

  const std::string& path() const { return path_; }

 private:
  enum class Outcome { Ok, Retry, Fatal };
  struct Slots;
  Slots readSlots();
  Outcome writeSlot(int slot, std::uint32_t sequence, int left_leaves, std::string& error);
  Outcome createFile(std::uint32_t sequence, int left_leaves, std::string& error);
  bool makeParentDirectories(std::string& error);

  std::string path_;
  reader::BookIdentity book_;
  Warn warn_;
  FileOps* ops_;
  bool scanned_ = false;    // the slots' state below is known (from load() or a save)
  int newest_slot_ = -1;    // slot holding the newest record known to be on disk; -1 none
  std::uint32_t sequence_ = 0;  // highest sequence written or seen
  std::string last_save_warning_;  // a failing save repeats its warning only when it changes
};

}  // namespace folio::platform
