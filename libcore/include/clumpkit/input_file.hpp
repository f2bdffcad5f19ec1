#pragma once
// Reading an input file whole, with the checks every reader needs before it parses: the path
// exists, is a regular file (not a directory, a device or a pipe) and is no larger than the kind
// of file can be. The file becomes one of the command's protected inputs (atomic_file.hpp).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace clumpkit {

// Throws clumpkit::Error naming the path and `kind` unless `path` is a regular file: missing, a
// loop of symbolic links or a path without permission, a directory, a device or a pipe (refused
// before any read: a pipe blocks a reader for ever).
void check_input_path(const std::filesystem::path& path, std::string_view kind);

// The bytes of `path`; throws clumpkit::Error naming the path and `kind` ("clump file", "TOML
// file", ...) when it is missing, not a regular file, larger than `max_bytes` or unreadable.
std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes, std::string_view kind);

}  // namespace clumpkit
