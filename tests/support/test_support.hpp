#pragma once
// Test helpers shared by every suite.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace auf::test {

/// A fresh folder under the system temp dir, removed at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Writes text to a file (creating parents).
void WriteText(const std::filesystem::path& path, const std::string& text);
std::string ReadText(const std::filesystem::path& path);

/// `../shared/data` next to the project, or nullopt when absent (tests then GTEST_SKIP).
std::optional<std::filesystem::path> SharedDataDir();

/// Runs `body`; passes when it throws auf::InputError whose message contains every fragment
/// and whose line() equals `line` (if line >= 0) and field() equals `field` (if not null).
testing::AssertionResult ThrowsInputError(const std::function<void()>& body, int line,
                                          const char* field,
                                          std::initializer_list<std::string> fragments = {});

}  // namespace auf::test

#define AUF_SKIP_WITHOUT_SHARED_DATA(var)                                                  \
  const auto var##_opt = ::auf::test::SharedDataDir();                                     \
  if (!var##_opt) GTEST_SKIP() << "../shared/data is absent: real-data check skipped";     \
  const std::filesystem::path var = *var##_opt
