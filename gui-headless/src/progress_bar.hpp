#pragma once
// A terminal progress bar for the CLI: drawn on stdout only when it is a terminal, and only
// once a stage has run for about a second, so quick commands and pipes stay quiet.

#include <chrono>
#include <string>
#include <string_view>

namespace auf::gui {

class ProgressBar {
 public:
  ProgressBar();
  ~ProgressBar();
  /// Progress callback for ProgressHooks.
  void Update(std::string_view stage, double fraction);
  /// Clears the bar line if one was drawn.
  void Finish();

 private:
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace auf::gui
