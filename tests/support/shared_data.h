#pragma once
// Where the tests find the shared motion capture (../shared/data, absent in a user's fresh
// clone): tests that need it skip with a message instead of failing.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <vector>

namespace toonamp::test {

inline std::filesystem::path mocap_dir() {
  return std::filesystem::path(TOONAMP_SHARED_DIR) / "data" / "mocap";
}

// Every .bvh below mocap_dir(), sorted; empty when the folder is absent.
inline std::vector<std::filesystem::path> mocap_files() {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(mocap_dir())) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(mocap_dir()))
    if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace toonamp::test

#define SKIP_WITHOUT_MOCAP()                                                       \
  if (!std::filesystem::is_directory(toonamp::test::mocap_dir()))                  \
  GTEST_SKIP() << "shared mocap folder absent (" << toonamp::test::mocap_dir().string() \
               << "); set TOONAMP_SHARED_DIR to run the mocap tests"
