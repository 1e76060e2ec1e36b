#pragma once
/// \file
/// Named spdlog loggers ("auf.core", "auf.robot", ...), all writing to stderr through one sink
/// so that stdout stays for command output. Levels follow Open3D: warning = the output is
/// likely not what the user expected.

#include <spdlog/spdlog.h>

#include <functional>
#include <memory>
#include <string_view>

namespace auf {

/// The logger `auf.<module>`, created on first use.
std::shared_ptr<spdlog::logger> Logger(std::string_view module);
/// Sets the level of every auf logger (existing and future).
void SetLogLevel(spdlog::level::level_enum level);

/// Progress and cancellation hooks for long routines (the GUI and the CLI progress bar use them).
struct ProgressHooks {
  /// Called with a stage label and the fraction done in [0, 1]. May be empty.
  std::function<void(std::string_view stage, double fraction)> progress;
  /// Returns true to ask the routine to stop; it then throws auf::Error("cancelled"). May be empty.
  std::function<bool()> cancel;

  void Report(std::string_view stage, double fraction) const {
    if (progress) progress(stage, fraction);
  }
  /// \throws Error if cancel() says so.
  void CheckCancel() const;
};

}  // namespace auf
