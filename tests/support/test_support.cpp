#include "support/test_support.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>

#include "auf/core/error.hpp"

namespace auf::test {

namespace fs = std::filesystem;

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = fs::temp_directory_path() /
          ("auf-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void WriteText(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::optional<fs::path> SharedDataDir() {
  const fs::path dir = AUF_SHARED_DATA_DIR;
  if (fs::is_directory(dir / "wifi") || fs::is_directory(dir / "maps")) return dir;
  return std::nullopt;
}

testing::AssertionResult ThrowsInputError(const std::function<void()>& body, int line,
                                          const char* field,
                                          std::initializer_list<std::string> fragments) {
  try {
    body();
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (line >= 0 && e.line() != static_cast<std::size_t>(line)) {
      return testing::AssertionFailure() << "line " << e.line() << " != " << line << ": " << what;
    }
    if (field && e.field() != field) {
      return testing::AssertionFailure() << "field '" << e.field() << "' != '" << field
                                         << "': " << what;
    }
    for (const std::string& fragment : fragments) {
      if (what.find(fragment) == std::string::npos) {
        return testing::AssertionFailure() << "message lacks '" << fragment << "': " << what;
      }
    }
    return testing::AssertionSuccess() << what;
  } catch (const std::exception& e) {
    return testing::AssertionFailure() << "threw another exception: " << e.what();
  }
  return testing::AssertionFailure() << "did not throw";
}

}  // namespace auf::test
