#pragma once
// Writes a file under a per-process temporary folder and returns its path.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace adit::test {

inline std::string tempFile(const std::string& name, const std::string& content) {
  const auto dir = std::filesystem::temp_directory_path() / ("adit_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p) << content;
  return p.string();
}

inline std::string tempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("adit_test_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  return dir.string();
}

}  // namespace adit::test
