#pragma once
// The gui suites' helper for running the real `auf` binary (AUF_CLI_PATH, set by CMake).

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/test_support.hpp"

namespace auf::test {

struct CommandResult {
  int exit_code;
  std::string out;
  std::string err;
};

/// Runs `auf ARGS` with stdout and stderr captured into files under `dir`.
inline CommandResult RunAuf(const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string command = std::string(AUF_CLI_PATH) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadText(out), ReadText(err)};
}

}  // namespace auf::test
