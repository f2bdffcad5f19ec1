#pragma once
// Files are written whole or not at all: into a temporary name beside the target, then renamed;
// never over one of the command's inputs, never over something that is not a regular file.
#include <filesystem>
#include <string_view>

namespace clumpkit {

// Writes `bytes` to `path` atomically; throws clumpkit::Error (naming the path and the
// reason) when the directory is missing or not writable, when `path` is one of this process's
// protected inputs (same file, by device and inode) or exists as something other than a regular
// file (a device, a pipe, a directory). Never leaves a partial file.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

// The checks write_file_atomically makes before it writes, on their own: a command calls it for
// each of its outputs before long work, so a bad output path fails at once, not at the end.
void check_output_path(const std::filesystem::path& path);

// Marks a file this process reads as input: write_file_atomically will refuse to replace it. The
// readers of meshes, clump files, sphere lists and configs call it.
void protect_input(const std::filesystem::path& path);

}  // namespace clumpkit
