#pragma once
// Private to the composition root: wall time of a stage.

#include <chrono>

namespace auf::gui {

class Stopwatch {
 public:
  double Seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace auf::gui
