#pragma once
// Files written so that what was computed is never lost: whole or not at all, on a full disk,
// a kill -9 or a second process in the same folder. Every write is checked; a failure is an
// IoError with the path and the OS's reason (exit code 4, kExitIo), and the file as it was
// before stays.
#include <optional>
#include <string>
#include <string_view>

#include "engine/errors.hpp"

namespace adit {

// Creates dir and its parents. A path through a file is bad input (InputError naming flag);
// anything else the OS refuses is an IoError.
void makeFolder(const std::string& dir, const std::string& flag);

// Writes text to path whole or not at all: into a temporary file beside it (every write
// checked), fsync'd, renamed over path, the folder fsync'd. On any failure the temporary
// file is removed, path is left as it was and IoError is thrown.
void writeFileAtomic(const std::string& path, std::string_view text);

// Appends text (one line or more) in one write, fsync'd. On a short or failed write the file
// is cut back to its old length, so no part of the text remains, and IoError is thrown.
void appendDurable(const std::string& path, std::string_view text);

// The whole file; nullopt when there is none; IoError when it is there but cannot be read.
std::optional<std::string> readWholeFile(const std::string& path);

// Removes path if it is there; IoError when it is there and cannot be removed.
void removeIfThere(const std::string& path);

// An exclusive lock on a folder (flock on DIR/.adit.lock) for the object's life. A second
// process asking for it is refused at once (InputError, exit 2) with the holder's pid. The
// lock goes with the process, also on kill -9.
class FolderLock {
 public:
  // `who` names the command in the refusal ("adit sweep").
  FolderLock(const std::string& dir, const std::string& who);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace adit
