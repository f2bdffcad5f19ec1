#pragma once
// Files are written whole or not at all: into a temporary name beside the target, then renamed;
// never over one of the command's inputs, never over something that is not a regular file.
#include <filesystem>
#include <string_view>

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
void protect_input(const std::filesystem::path& path);

// One command's inputs: the files protected while a scope lives are released when it ends, so a
// long-lived process (a test runner, the Python module, a study of many piles) does not go on
// guarding what an earlier command read. Scopes nest; inputs read outside any scope stay
// protected for the life of the process (still only while they are at their path).
class InputScope {
 public:
  InputScope();
  ~InputScope();
  InputScope(const InputScope&) = delete;
  InputScope& operator=(const InputScope&) = delete;

 private:
  unsigned long id_;
};

}  // namespace clumpkit
