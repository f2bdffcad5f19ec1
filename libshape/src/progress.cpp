#include "clumpkit/progress.hpp"

#include <mutex>

namespace clumpkit {
namespace {

std::mutex sink_mutex;
ProgressSink current_sink;

}  // namespace

void set_progress_sink(ProgressSink sink) {
  const std::lock_guard<std::mutex> lock(sink_mutex);
  current_sink = std::move(sink);
}

void report_progress(std::string_view task, double fraction) {
  const std::lock_guard<std::mutex> lock(sink_mutex);
  if (current_sink) current_sink(task, fraction);
}

}  // namespace clumpkit
