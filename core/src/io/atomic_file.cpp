#include "auf/core/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "auf/core/error.hpp"

namespace auf {

namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> g_counter{0};

std::string UniqueSuffix() {
  return std::to_string(::getpid()) + "-" + std::to_string(g_counter.fetch_add(1));
}

void CreateParent(const fs::path& path) {
  const fs::path parent = path.parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw IoError(parent.string() + ": cannot create folder: " + ec.message());
}
}  // namespace

void WriteFileAtomically(const fs::path& path, std::string_view bytes) {
  CreateParent(path);
  const fs::path temp = path.parent_path() / ("." + path.filename().string() + ".tmp-" +
                                              UniqueSuffix());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(temp.string() + ": cannot create: " + std::strerror(errno));
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      ::unlink(temp.c_str());
      throw IoError(path.string() + ": write failed: " + reason);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temp.c_str());
    throw IoError(path.string() + ": flush failed: " + reason);
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temp.c_str());
    throw IoError(path.string() + ": rename failed: " + reason);
  }
}

StagedDirectory::StagedDirectory(fs::path final_path) : final_path_(std::move(final_path)) {
  if (final_path_.filename().empty()) final_path_ = final_path_.parent_path();
  std::error_code ec;
  if (fs::exists(final_path_, ec) && !fs::is_directory(final_path_, ec)) {
    throw IoError(final_path_.string() + ": exists and is not a folder");
  }
  CreateParent(fs::absolute(final_path_));
  staging_path_ = fs::absolute(final_path_).parent_path() /
                  ("." + final_path_.filename().string() + ".staging-" + UniqueSuffix());
  fs::create_directory(staging_path_, ec);
  if (ec) throw IoError(staging_path_.string() + ": cannot create folder: " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_path_, ec);
  }
}

void StagedDirectory::Commit() {
  if (committed_) return;
  std::error_code ec;
  fs::path aside;
  if (fs::exists(final_path_, ec)) {
    aside = staging_path_.parent_path() /
            ("." + final_path_.filename().string() + ".old-" + UniqueSuffix());
    fs::rename(final_path_, aside, ec);
    if (ec) throw IoError(final_path_.string() + ": cannot move the previous run aside: " +
                          ec.message());
  }
  fs::rename(staging_path_, final_path_, ec);
  if (ec) {
    std::error_code restore_ec;
    if (!aside.empty()) fs::rename(aside, final_path_, restore_ec);
    throw IoError(final_path_.string() + ": cannot rename the finished run into place: " +
                  ec.message());
  }
  committed_ = true;
  if (!aside.empty()) fs::remove_all(aside, ec);
}

}  // namespace auf
