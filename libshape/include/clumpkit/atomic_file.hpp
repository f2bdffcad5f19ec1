#pragma once
// Files are written whole or not at all: into a temporary name beside the target, then renamed.
#include <filesystem>
#include <string_view>

namespace clumpkit {

// Writes `bytes` to `path` atomically; throws clumpkit::Error (naming the path and the
// reason) when the directory is missing or not writable. Never leaves a partial file.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace clumpkit
