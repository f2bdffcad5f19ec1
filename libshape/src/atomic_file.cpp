#include "clumpkit/atomic_file.hpp"

#include "clumpkit/error.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace clumpkit {
namespace {

// A protected input: where it was read, what it was, and the scope (0: none) that read it.
struct ProtectedInput {
  std::filesystem::path path;
  dev_t device;
  ino_t inode;
  unsigned long scope;
};

std::mutex inputs_mutex;                 // guards the three below
std::vector<ProtectedInput> inputs;      // every input still protected
std::vector<unsigned long> open_scopes;  // the live InputScopes, innermost last
unsigned long last_scope_id = 0;

// True while `input` is still the file at its path (not deleted, not replaced by another file).
bool still_at_its_path(const ProtectedInput& input) {
  struct stat st {};
  return ::stat(input.path.c_str(), &st) == 0 && st.st_dev == input.device && st.st_ino == input.inode;
}

// Removes the `NAME.tmp.PID` files in `dir` left by writes whose process no longer exists (a
// killed run): they are never an output, and would otherwise stay. Each directory is swept once
// per process, at its first write, not at every frame written into it; the set of directories
// swept is bounded (a long-lived process that writes into ever new directories forgets them, and
// a directory swept again costs one listing).
void remove_stale_temporaries(const std::filesystem::path& dir) {
  constexpr std::size_t most_remembered = 4096;
  static std::mutex swept_mutex;
  static std::set<std::string> swept;
  {
    const std::lock_guard<std::mutex> lock(swept_mutex);
    if (swept.size() >= most_remembered) swept.clear();
    if (!swept.insert(std::filesystem::absolute(dir).lexically_normal().string()).second) return;
  }
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string file = it->path().filename().string();
    const auto at = file.rfind(".tmp.");
    if (at == std::string::npos) continue;
    const std::string pid_text = file.substr(at + 5);
    if (pid_text.empty() || pid_text.size() > 9 || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(pid_text);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) std::filesystem::remove(it->path(), ec);
  }
}

}  // namespace

void protect_input(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;  // the reader reports a missing file itself
  std::error_code ec;
  std::filesystem::path where = std::filesystem::absolute(path, ec);  // a later chdir does not move it
  if (ec) where = path;
  const std::lock_guard<std::mutex> lock(inputs_mutex);
  const unsigned long scope = open_scopes.empty() ? 0 : open_scopes.back();
  for (const auto& input : inputs)
    if (input.device == st.st_dev && input.inode == st.st_ino && input.path == where && input.scope == scope)
      return;  // a file read again is held once
  inputs.push_back({where, st.st_dev, st.st_ino, scope});
}

InputScope::InputScope() {
  const std::lock_guard<std::mutex> lock(inputs_mutex);
  id_ = ++last_scope_id;
  open_scopes.push_back(id_);
}

InputScope::~InputScope() {
  const std::lock_guard<std::mutex> lock(inputs_mutex);
  std::erase_if(inputs, [this](const ProtectedInput& input) { return input.scope == id_; });
  std::erase(open_scopes, id_);
}

void check_output_path(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    if (std::filesystem::exists(dir, ec))
      throw Error("cannot write '" + path.string() + "': '" + dir.string() + "' is a file, not a directory");
    throw Error("cannot write '" + path.string() + "': directory '" + dir.string() +
                "' does not exist; create it first");
  }
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      throw Error("cannot write '" + path.string() + "': it exists and is not a regular file (a directory, device, " +
                  "pipe or link); choose a file path");
    const std::lock_guard<std::mutex> lock(inputs_mutex);
    std::erase_if(inputs, [](const ProtectedInput& input) { return !still_at_its_path(input); });
    const bool is_input = std::any_of(inputs.begin(), inputs.end(), [&](const ProtectedInput& input) {
      return input.device == st.st_dev && input.inode == st.st_ino;
    });
    if (is_input)
      throw Error("cannot write '" + path.string() + "': it is an input of this command and writing there would " +
                  "destroy it; choose another output path");
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  check_output_path(path);
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  remove_stale_temporaries(dir);
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f)
    throw Error("cannot write '" + path.string() + "': " + std::strerror(errno) +
                "; choose a writable output location");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !flushed || !closed) {
    std::filesystem::remove(tmp, ec);
    throw Error("cannot write '" + path.string() + "': write failed (disk full?)");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error("cannot write '" + path.string() + "': rename failed; choose a writable output location");
  }
}

}  // namespace clumpkit
