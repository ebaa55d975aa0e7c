#pragma once
// The reading position on disk, safe against a power cut at any byte: whatever is cut, a later
// load finds the old position, the new one, or none (with one warning naming the file) -- never a
// crash or a wrong book's leaf. Works where rename is atomic (ext4) and where it is not (vfat).
#include <functional>
#include <optional>
#include <string>

#include "reader/position_record.h"

namespace folio::platform {

// Where the state file of a book lives: `state_option` (--state FILE) if given, else
// $STATE_DIRECTORY (systemd's StateDirectory=), else $XDG_STATE_HOME/folio/, else
// ~/.local/state/folio/; one file per book, named after the book folder and its hash
// ("<folder>-<16 hex>.pos"). `env` looks a variable up (nullptr = unset; tests pass a fake).
std::string positionFilePath(const std::string& book_dir, const reader::BookIdentity& book,
                             const std::string& state_option,
                             const std::function<const char*(const char*)>& env);

class PositionFile {
 public:
  using Warn = std::function<void(const std::string& line)>;
  PositionFile(std::string path, reader::BookIdentity book, Warn warn);

  // The saved position; nullopt when the file is missing, truncated, zero-filled, corrupt or of
  // another book (each but "missing" gives one warning naming the file and what was found).
  std::optional<reader::ReadingPosition> load();
  // Saves left_leaves durably (returns after the data and the directory entry are on disk).
  // false (with one warning) when it could not; the old position is then still readable.
  // After an fsync error the whole record is written again, never fsync retried alone.
  bool save(int left_leaves);

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  reader::BookIdentity book_;
  Warn warn_;
  std::uint32_t sequence_ = 0;
};

}  // namespace folio::platform
