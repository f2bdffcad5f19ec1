#pragma once
// Progress of long work (a union of hundreds of spheres, say), for whoever shows it: the CLI
// sets a sink that prints to stderr; without one, reports go nowhere. Thread-safe.
#include <functional>
#include <string_view>

namespace clumpkit {

using ProgressSink = std::function<void(std::string_view task, double fraction)>;

void set_progress_sink(ProgressSink sink);
// fraction in [0, 1]; 1 ends the task.
void report_progress(std::string_view task, double fraction);

}  // namespace clumpkit
