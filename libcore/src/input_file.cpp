#include "clumpkit/input_file.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

namespace clumpkit {

void check_input_path(const std::filesystem::path& path, std::string_view kind) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)  // a loop of links, a directory without permission
    throw Error(fmt::format("cannot read '{}': {}; check the path", path.string(), ec.message()));
  if (ec || !std::filesystem::exists(status))
    throw Error(fmt::format("cannot read '{}': no such file; check the path", path.string()));
  if (std::filesystem::is_directory(status))
    throw Error(fmt::format("cannot read '{}': it is a directory, not a {}", path.string(), kind));
  if (!std::filesystem::is_regular_file(status))
    throw Error(fmt::format("cannot read '{}': not a regular file (a device or a pipe); give a {}", path.string(), kind));
}

std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes, std::string_view kind) {
  check_input_path(path, kind);
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) > max_bytes)
    throw Error(fmt::format("'{}' is larger than {} MB: not a {}", path.string(), max_bytes >> 20, kind));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot read '{}': permission denied or unreadable", path.string()));
  protect_input(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace clumpkit
