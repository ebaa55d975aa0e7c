// The reading position on disk: two CRC-checked slots, saved in place (design and reasons in
// position_file.h).
#include "platform/linux/position_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace folio::platform {
namespace {

using reader::kPositionRecordBytes;
using reader::RecordStatus;

std::string errorText(int negative_errno) { return std::strerror(-negative_errno); }

// Errors that writing the same bytes again cannot cure: give up at once.
bool permanent(int negative_errno) {
  switch (-negative_errno) {
    case ENOSPC: case EDQUOT: case EROFS: case EACCES: case EPERM: case EISDIR: case ENOTDIR:
    case ENOENT: case ENAMETOOLONG: case ELOOP: case EFBIG: case EBADF: case EINVAL: case ENXIO:
    case ESPIPE:
      return true;
    default:
      return false;  // EIO and anything unexpected: write the whole record again
  }
}

std::string parentOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// The book folder's name as part of a file name: the last component (".", ".." and "/" resolved
// through the absolute path), characters vfat refuses and control characters replaced by '_',
// at most 96 bytes (cut on a UTF-8 character boundary).
std::string folderName(const std::string& book_dir) {
  std::string d = book_dir;
  while (d.size() > 1 && d.back() == '/') d.pop_back();
  std::string name = d.substr(d.find_last_of('/') == std::string::npos ? 0 : d.find_last_of('/') + 1);
  if (name.empty() || name == "." || name == "..") {
    std::error_code ec;
    const std::filesystem::path abs = std::filesystem::absolute(d.empty() ? "." : d, ec);
    name = ec ? std::string() : abs.lexically_normal().filename().string();
    if (name.empty()) name = abs.lexically_normal().parent_path().filename().string();
  }
  if (name.empty() || name == "." || name == "..") name = "book";
  for (char& c : name) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || std::strchr("\"*:<>?\\|/", c) != nullptr) c = '_';
  }
  constexpr std::size_t kMaxName = 96;
  if (name.size() > kMaxName) {
    std::size_t cut = kMaxName;
    while (cut > 0 && (static_cast<unsigned char>(name[cut]) & 0xC0) == 0x80) --cut;
    name.resize(cut);
  }
  return name;
}

const char* variable(const std::function<const char*(const char*)>& env, const char* name) {
  const char* v = env ? env(name) : nullptr;
  return v != nullptr && *v != '\0' ? v : nullptr;
}

}  // namespace

// ---- the real system calls ----------------------------------------------------------------

int FileOps::open(const char* path, int flags, unsigned mode) {
  for (;;) {
    const int fd = ::open(path, flags, static_cast<mode_t>(mode));
    if (fd >= 0) return fd;
    if (errno != EINTR) return -errno;
  }
}
long FileOps::pread(int fd, void* buf, std::size_t n, std::int64_t offset) {
  for (;;) {
    const ssize_t r = ::pread(fd, buf, n, static_cast<off_t>(offset));
    if (r >= 0) return static_cast<long>(r);
    if (errno != EINTR) return -errno;
  }
}
long FileOps::pwrite(int fd, const void* buf, std::size_t n, std::int64_t offset) {
  for (;;) {
    const ssize_t r = ::pwrite(fd, buf, n, static_cast<off_t>(offset));
    if (r >= 0) return static_cast<long>(r);
    if (errno != EINTR) return -errno;
  }
}
// fsync and close are not retried on EINTR: a second call could report a success the first one
// did not have (close: the fd may already be gone).
int FileOps::fsync(int fd) { return ::fsync(fd) == 0 ? 0 : -errno; }
int FileOps::fdatasync(int fd) { return ::fdatasync(fd) == 0 ? 0 : -errno; }
int FileOps::close(int fd) { return ::close(fd) == 0 ? 0 : -errno; }
int FileOps::rename(const char* from, const char* to) { return ::rename(from, to) == 0 ? 0 : -errno; }
int FileOps::unlink(const char* path) { return ::unlink(path) == 0 ? 0 : -errno; }
int FileOps::mkdir(const char* path, unsigned mode) {
  return ::mkdir(path, static_cast<mode_t>(mode)) == 0 ? 0 : -errno;
}

FileOps& systemFileOps() {
  static FileOps ops;
  return ops;
}

// ---- the path --------------------------------------------------------------------------------

std::string positionFilePath(const std::string& book_dir, const reader::BookIdentity& book,
                             const std::string& state_option,
                             const std::function<const char*(const char*)>& env) {
  if (!state_option.empty()) return state_option;
  std::string dir;
  if (const char* sd = variable(env, "STATE_DIRECTORY")) {
    dir = sd;
    dir = dir.substr(0, dir.find(':'));
  }
  if (dir.empty()) {
    const char* xdg = variable(env, "XDG_STATE_HOME");
    if (xdg != nullptr && xdg[0] == '/') {
      dir = xdg;
      while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
      dir += dir == "/" ? "folio" : "/folio";
    }
  }
  if (dir.empty()) {
    if (const char* home = variable(env, "HOME")) {
      dir = home;
      while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
      dir += dir == "/" ? ".local/state/folio" : "/.local/state/folio";
    }
  }
  if (dir.empty())
    throw std::runtime_error(
        "no place for the reading position: give --state FILE, or set STATE_DIRECTORY, "
        "XDG_STATE_HOME or HOME");
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(book.hash));
  return (dir == "/" ? "" : dir) + "/" + folderName(book_dir) + "-" + hex + ".pos";
}

// ---- the file --------------------------------------------------------------------------------

struct PositionFile::Slots {
  bool missing = false;      // no such file (ENOENT)
  int open_error = 0;        // -errno of open or read, other than ENOENT
  long bytes[2] = {0, 0};    // bytes read at each slot's offset
  RecordStatus status[2] = {RecordStatus::Empty, RecordStatus::Empty};
  reader::ReadingPosition pos[2];
  bool zero[2] = {true, true};  // every byte read was zero
  int best = -1;             // the valid slot with the newer sequence
};

PositionFile::PositionFile(std::string path, reader::BookIdentity book, Warn warn, FileOps* ops)
    : path_(std::move(path)), book_(book), warn_(std::move(warn)),
      ops_(ops != nullptr ? ops : &systemFileOps()) {}

PositionFile::Slots PositionFile::readSlots() {
  Slots s;
  const int fd = ops_->open(path_.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, 0);
  if (fd < 0) {
    if (fd == -ENOENT) s.missing = true;
    else s.open_error = fd;
    return s;
  }
  for (int i = 0; i < 2; ++i) {
    std::uint8_t buf[kPositionRecordBytes] = {};
    long got = 0;
    while (got < long(sizeof buf)) {
      const long r = ops_->pread(fd, buf + got, sizeof buf - std::size_t(got),
                                 kPositionSlotOffsets[i] + got);
      if (r < 0) {
        s.open_error = int(r);
        break;
      }
      if (r == 0) break;
      got += r;
    }
    if (s.open_error != 0) break;
    s.bytes[i] = got;
    for (long k = 0; k < got; ++k) s.zero[i] = s.zero[i] && buf[k] == 0;
    s.status[i] = reader::decodePosition(buf, std::size_t(got), book_, s.pos[i]);
    if (s.status[i] == RecordStatus::Ok &&
        (s.best < 0 || reader::sequenceNewer(s.pos[i].sequence, s.pos[s.best].sequence)))
      s.best = i;
  }
  ops_->close(fd);
  return s;
}

std::optional<reader::ReadingPosition> PositionFile::load() {
  const Slots s = readSlots();
  scanned_ = true;
  newest_slot_ = -1;
  sequence_ = 0;
  if (s.missing) return std::nullopt;
  if (s.open_error != 0) {
    warn_(path_ + ": cannot read the reading position: " + errorText(s.open_error));
    return std::nullopt;
  }
  for (int i = 0; i < 2; ++i)
    if (s.status[i] == RecordStatus::Ok && reader::sequenceNewer(s.pos[i].sequence, sequence_))
      sequence_ = s.pos[i].sequence;
  if (s.best >= 0) {
    newest_slot_ = s.best;
    return s.pos[s.best];
  }
  std::string what;
  if (s.bytes[0] == 0) what = "empty file";
  else if (s.bytes[0] < long(kPositionRecordBytes))
    what = "truncated (" + std::to_string(s.bytes[0]) + " bytes)";
  else if (s.status[0] == RecordStatus::Foreign || s.status[1] == RecordStatus::Foreign)
    what = "the position of another book or another edition of this one";
  else if (s.zero[0] && s.zero[1]) what = "zero-filled";
  else what = "corrupt (no slot with a valid record)";
  warn_(path_ + ": no reading position (" + what + "); the book opens at its opening leaf");
  return std::nullopt;
}

bool PositionFile::makeParentDirectories(std::string& error) {
  const std::string parent = parentOf(path_);
  std::string prefix;
  std::size_t pos = 0;
  while (pos <= parent.size()) {
    std::size_t next = parent.find('/', pos);
    if (next == std::string::npos) next = parent.size();
    prefix = parent.substr(0, next);
    pos = next + 1;
    if (prefix.empty() || prefix == "." || prefix == "..") continue;
    const int r = ops_->mkdir(prefix.c_str(), 0700);
    if (r != 0 && r != -EEXIST) {
      error = "cannot create the directory " + prefix + ": " + errorText(r);
      return false;
    }
  }
  return true;
}

namespace {
// Writes all `n` bytes (a short write continues where it stopped); 0 or -errno.
long writeAll(FileOps& ops, int fd, const std::uint8_t* data, std::size_t n, std::int64_t off) {
  std::size_t done = 0;
  while (done < n) {
    const long r = ops.pwrite(fd, data + done, n - done, off + std::int64_t(done));
    if (r < 0) return r;
    if (r == 0) return -EIO;  // no progress: treat as an I/O error (written again, bounded)
    done += std::size_t(r);
  }
  return 0;
}
}  // namespace

PositionFile::Outcome PositionFile::writeSlot(int slot, std::uint32_t sequence, int left_leaves,
                                              std::string& error) {
  std::uint8_t rec[kPositionRecordBytes];
  reader::encodePosition(book_, {sequence, left_leaves}, rec);
  const int fd = ops_->open(path_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, 0);
  if (fd < 0) {
    error = "open: " + errorText(fd);
    return permanent(fd) ? Outcome::Fatal : Outcome::Retry;
  }
  Outcome out = Outcome::Ok;
  if (const long w = writeAll(*ops_, fd, rec, sizeof rec, kPositionSlotOffsets[slot]); w < 0) {
    error = "write: " + errorText(int(w));
    out = permanent(int(w)) ? Outcome::Fatal : Outcome::Retry;
  } else if (const int f = ops_->fdatasync(fd); f != 0) {
    error = "fdatasync: " + errorText(f);
    out = (f == -ENOSPC || f == -EDQUOT) ? Outcome::Fatal : Outcome::Retry;
  }
  const int c = ops_->close(fd);
  if (out == Outcome::Ok && c != 0 && c != -EINTR) {
    error = "close: " + errorText(c);
    out = Outcome::Retry;
  }
  return out;
}

PositionFile::Outcome PositionFile::createFile(std::uint32_t sequence, int left_leaves,
                                               std::string& error) {
  std::uint8_t file[kPositionFileBytes] = {};
  std::uint8_t rec[kPositionRecordBytes];
  reader::encodePosition(book_, {sequence, left_leaves}, rec);
  std::memcpy(file + kPositionSlotOffsets[0], rec, sizeof rec);
  const std::string tmp = path_ + ".tmp";
  const int fd = ops_->open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOCTTY, 0600);
  if (fd < 0) {
    error = "create " + tmp + ": " + errorText(fd);
    return permanent(fd) ? Outcome::Fatal : Outcome::Retry;
  }
  Outcome out = Outcome::Ok;
  if (const long w = writeAll(*ops_, fd, file, sizeof file, 0); w < 0) {
    error = "write " + tmp + ": " + errorText(int(w));
    out = permanent(int(w)) ? Outcome::Fatal : Outcome::Retry;
  } else if (const int f = ops_->fsync(fd); f != 0) {
    error = "fsync " + tmp + ": " + errorText(f);
    out = (f == -ENOSPC || f == -EDQUOT) ? Outcome::Fatal : Outcome::Retry;
  }
  const int c = ops_->close(fd);
  if (out == Outcome::Ok && c != 0 && c != -EINTR) {
    error = "close " + tmp + ": " + errorText(c);
    out = Outcome::Retry;
  }
  if (out == Outcome::Ok) {
    if (const int r = ops_->rename(tmp.c_str(), path_.c_str()); r != 0) {
      error = "rename " + tmp + ": " + errorText(r);
      out = permanent(r) ? Outcome::Fatal : Outcome::Retry;
    }
  }
  if (out != Outcome::Ok) {
    ops_->unlink(tmp.c_str());  // best effort: the old file (if any) was never touched
    return out;
  }
  // The rename is durable only once the directory is: fsync it (EINVAL: this filesystem cannot
  // sync a directory, there is nothing more to do).
  const std::string dir = parentOf(path_);
  const int dfd = ops_->open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC, 0);
  if (dfd < 0) {
    error = "open directory " + dir + ": " + errorText(dfd);
    return permanent(dfd) ? Outcome::Fatal : Outcome::Retry;
  }
  const int f = ops_->fsync(dfd);
  ops_->close(dfd);
  if (f != 0 && f != -EINVAL) {
    error = "fsync directory " + dir + ": " + errorText(f);
    return Outcome::Retry;
  }
  return Outcome::Ok;
}

bool PositionFile::save(int left_leaves) {
  std::string error;
  bool ok = false;
  if (makeParentDirectories(error)) {
    // The slots as they are now (checked every save: the file may have been removed or
    // replaced since). The first time, they also say which slot holds the newest record.
    const Slots now = readSlots();
    if (!scanned_) {
      for (int i = 0; i < 2; ++i)
        if (now.status[i] == RecordStatus::Ok &&
            reader::sequenceNewer(now.pos[i].sequence, sequence_))
          sequence_ = now.pos[i].sequence;
      newest_slot_ = now.best;
      scanned_ = true;
    }
    // Missing, or too short for both slots: create it whole. A directory or an unreadable file
    // in its place: the open in writeSlot() reports it.
    const bool create =
        now.missing || (now.open_error == 0 && now.bytes[1] < long(kPositionRecordBytes));
    if (create) newest_slot_ = -1;
    const int slot = newest_slot_ == 0 ? 1 : 0;
    const std::uint32_t sequence = sequence_ + 1;
    Outcome out = Outcome::Retry;
    for (int attempt = 0; attempt < kSaveAttempts && out == Outcome::Retry; ++attempt) {
      out = create ? createFile(sequence, left_leaves, error)
                   : writeSlot(slot, sequence, left_leaves, error);
    }
    if (out == Outcome::Ok) {
      ok = true;
      newest_slot_ = slot;
      sequence_ = sequence;
    } else {
      // Whatever the failed slot now holds, the next save writes it again with a higher
      // sequence; the other slot (newest_slot_) is left alone.
      sequence_ = sequence;
      if (out == Outcome::Retry) error += " (" + std::to_string(kSaveAttempts) + " attempts)";
    }
  }
  if (ok) {
    last_save_warning_.clear();
    return true;
  }
  const std::string line =
      path_ + ": could not save the reading position: " + error + "; the previous one is kept";
  if (line != last_save_warning_) warn_(line);
  last_save_warning_ = line;
  return false;
}

}  // namespace folio::platform
