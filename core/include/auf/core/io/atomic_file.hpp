#pragma once
/// \file
/// Atomic outputs: a file is written under a temporary name in the same folder, flushed and
/// renamed over the target, so a reader sees the old file or the new one, never a partial one.
/// A folder is assembled under a staging name and swapped in by StagedDirectory::Commit().

#include <filesystem>
#include <string_view>

namespace auf {

/// Writes `bytes` to `path` atomically. Creates missing parent folders.
/// \throws IoError naming the path on any failure; the previous file is then untouched.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// A folder that appears under its final name only when complete.
///
/// The constructor creates `<parent>/.<name>.staging-<pid>-<n>`; write everything into path().
/// Commit() moves an existing folder at the final name aside, renames the staging folder to
/// the final name and then deletes the old one. Destroying an uncommitted StagedDirectory
/// removes the staging folder, so a failed run leaves earlier output as it was.
class StagedDirectory {
 public:
  /// \throws IoError if the parent cannot be created or `final_path` is an existing file.
  explicit StagedDirectory(std::filesystem::path final_path);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// The staging folder to write into.
  const std::filesystem::path& path() const { return staging_path_; }
  const std::filesystem::path& final_path() const { return final_path_; }
  /// Swaps the staging folder in. \throws IoError; on failure the old folder is restored.
  void Commit();
  bool committed() const { return committed_; }

 private:
  std::filesystem::path final_path_;
  std::filesystem::path staging_path_;
  bool committed_ = false;
};

}  // namespace auf
