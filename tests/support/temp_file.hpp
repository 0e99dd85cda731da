#pragma once
// Files for tests under one per-process temporary folder, removed when the process that made
// it ends (ADIT_KEEP_TEST_FILES=1 keeps it, to look at after a failure). A child forked from
// a test that exits normally leaves it alone: only the process that made it removes it.
#include <sys/types.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace adit::test {

namespace detail {
struct TestFolder {
  pid_t owner = ::getpid();
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("adit_test_" + std::to_string(::getpid()));
  TestFolder() { std::filesystem::create_directories(path); }
  ~TestFolder() {
    if (::getpid() != owner || std::getenv("ADIT_KEEP_TEST_FILES") != nullptr) return;
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};
}  // namespace detail

// The folder itself, made on first use.
inline const std::filesystem::path& testFolder() {
  static const detail::TestFolder folder;
  return folder.path;
}

// A path in the folder for a file the test makes itself (nothing is written).
inline std::string tempPath(const std::string& name) { return (testFolder() / name).string(); }

// Writes content to a file in the folder and returns its path.
inline std::string tempFile(const std::string& name, const std::string& content) {
  const std::string p = tempPath(name);
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

// A path in the folder for a folder the test makes (removed first, if a test left one).
inline std::string tempDir(const std::string& name) {
  const auto dir = testFolder() / name;
  std::filesystem::remove_all(dir);
  return dir.string();
}

}  // namespace adit::test
