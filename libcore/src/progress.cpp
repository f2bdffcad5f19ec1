#include "clumpkit/progress.hpp"

#include <algorithm>
#include <mutex>
#include <utility>
#include <vector>

namespace clumpkit {
namespace {

// The live ProgressScopes, latest last: empty whenever no command runs.
struct Sinks {
  std::mutex mutex;
  std::vector<const ProgressScope*> live;
};

Sinks& sinks() {
  static Sinks s;
  return s;
}

}  // namespace

ProgressScope::ProgressScope(ProgressSink sink) : sink_(std::move(sink)) {
  const std::lock_guard<std::mutex> lock(sinks().mutex);
  sinks().live.push_back(this);
}

ProgressScope::~ProgressScope() {
  const std::lock_guard<std::mutex> lock(sinks().mutex);
  std::erase(sinks().live, this);
}

void report_progress(std::string_view task, double fraction) {
  const std::lock_guard<std::mutex> lock(sinks().mutex);
  if (!sinks().live.empty() && sinks().live.back()->sink_) sinks().live.back()->sink_(task, fraction);
}

}  // namespace clumpkit
