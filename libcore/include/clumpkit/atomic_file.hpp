#pragma once
// Files are written whole or not at all: into a temporary name beside the target, then renamed;
// never over one of the command's inputs, never over something that is not a regular file.
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace clumpkit {

// Writes `bytes` to `path` atomically; throws clumpkit::Error (naming the path and the
// reason) when the directory is missing or not writable, when `path` is one of the command's
// protected inputs (same file, by device and inode) or exists as something other than a regular
// file (a device, a pipe, a directory). Never leaves a partial file.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

// The checks write_file_atomically makes before it writes, on their own: a command calls it for
// each of its outputs before long work, so a bad output path fails at once, not at the end.
void check_output_path(const std::filesystem::path& path);

// Marks a file the command reads as input: write_file_atomically will refuse to replace it. The
// readers of meshes, clump files, sphere lists and configs call it. An input is protected while
// it is still at the path it was read from with the identity (device, inode) it had then: once
// it is deleted or replaced, the filesystem may give its inode to a new file, which is not it.
// Only inside an InputScope: a file read outside every scope is not remembered.
void protect_input(const std::filesystem::path& path);

// One command's inputs, held by the object that runs the command (the CLI's main, each Python
// call): the files read while it lives are protected, and released with it, so that nothing a
// command read outlives it in a long-lived process (a test runner, the Python module, a study of
// many piles). Scopes nest (the inputs of every live scope are protected). The directories a
// command has swept of stale temporaries are remembered here too (at most 4096), so each is
// listed once per command, not at every frame written into it.
class InputScope {
 public:
  InputScope();
  ~InputScope();
  InputScope(const InputScope&) = delete;
  InputScope& operator=(const InputScope&) = delete;

  struct Input {  // where it was read, and what it was then
    std::filesystem::path path;
    std::uint64_t device, inode;
  };

 private:
  friend struct InputScopes;
  std::vector<Input> inputs_;
  std::set<std::string> swept_;
};

}  // namespace clumpkit
