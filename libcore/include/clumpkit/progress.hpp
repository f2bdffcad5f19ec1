#pragma once
// Progress of long work (a union of hundreds of spheres, say), for whoever shows it: the command
// that runs the work holds a ProgressSink for its length (the CLI's prints to stderr); with none,
// reports go nowhere. Thread-safe.
#include <functional>
#include <string_view>

namespace clumpkit {

using ProgressSink = std::function<void(std::string_view task, double fraction)>;

// While it lives, reports go to `sink` (the latest of nested ones); when it ends, to the one
// before it, or nowhere: a library call leaves no sink behind.
class ProgressScope {
 public:
  explicit ProgressScope(ProgressSink sink);
  ~ProgressScope();
  ProgressScope(const ProgressScope&) = delete;
  ProgressScope& operator=(const ProgressScope&) = delete;

 private:
  friend void report_progress(std::string_view task, double fraction);
  ProgressSink sink_;
};

// fraction in [0, 1]; 1 ends the task.
void report_progress(std::string_view task, double fraction);

}  // namespace clumpkit
