#pragma once
// Runs the real clumpkit binary and captures its exit status, stdout and stderr.
#include <filesystem>
#include <string>

namespace clumpkit::test {

struct CommandResult {
  int status = -1;
  std::string out, err;
};

// Runs `clumpkit <args>` through the shell (args are passed as written).
CommandResult run_clumpkit(const std::string& args);
std::string source_path(const std::string& relative);  // path inside the source tree
std::string shell_quote(const std::filesystem::path& path);  // 'path' for run_clumpkit arguments

}  // namespace clumpkit::test
