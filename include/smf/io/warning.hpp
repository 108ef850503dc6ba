#pragma once
// Non-fatal problems in input data (a BVH frame count that disagrees with its rows, a keypoint
// interpolated because the source lacks it) go through one handler: stderr by default,
// replaceable (e.g. to collect them in a test or a GUI).
#include <functional>
#include <iostream>
#include <string>
#include <utility>

namespace smf {

using WarningHandler = std::function<void(const std::string&)>;

inline WarningHandler& warning_handler() {
  static WarningHandler h = [](const std::string& m) { std::cerr << "smf warning: " << m << "\n"; };
  return h;
}

inline void warn(const std::string& message) {
  if (warning_handler()) warning_handler()(message);
}

// Installs a handler for the guard's lifetime, restoring the previous one after.
class WarningCapture {
 public:
  explicit WarningCapture(WarningHandler h) : previous_(std::move(warning_handler())) { warning_handler() = std::move(h); }
  WarningCapture(const WarningCapture&) = delete;
  WarningCapture& operator=(const WarningCapture&) = delete;
  ~WarningCapture() { warning_handler() = std::move(previous_); }

 private:
  WarningHandler previous_;
};

}  // namespace smf
