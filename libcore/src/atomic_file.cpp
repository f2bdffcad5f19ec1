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
#include <string>
#include <utility>
#include <vector>

namespace clumpkit {

// The live InputScopes, innermost (latest) last: the one registry of this file, empty whenever
// no command runs. It holds no inputs of its own; each scope holds what it read.
struct InputScopes {
  std::mutex mutex;
  std::vector<InputScope*> live;

  static InputScopes& get() {
    static InputScopes scopes;
    return scopes;
  }
  static std::vector<InputScope::Input>& inputs(InputScope* s) { return s->inputs_; }
  static std::set<std::string>& swept(InputScope* s) { return s->swept_; }
};

namespace {

// True while `input` is still the file at its path (not deleted, not replaced by another file).
bool still_at_its_path(const InputScope::Input& input) {
  struct stat st {};
  return ::stat(input.path.c_str(), &st) == 0 && st.st_dev == input.device && st.st_ino == input.inode;
}

// True when the file `st` is one of the live scopes' inputs still at its path.
bool is_protected_input(const struct stat& st) {
  InputScopes& scopes = InputScopes::get();
  const std::lock_guard<std::mutex> lock(scopes.mutex);
  for (InputScope* s : scopes.live)
    for (const auto& input : InputScopes::inputs(s))
      if (input.device == st.st_dev && input.inode == st.st_ino && still_at_its_path(input)) return true;
  return false;
}

// True when `dir` still needs its sweep: always outside every scope, else once per command (the
// innermost scope remembers at most 4096 directories, then forgets them all and lists again).
bool first_sweep_of(const std::filesystem::path& dir) {
  constexpr std::size_t most_remembered = 4096;
  InputScopes& scopes = InputScopes::get();
  const std::lock_guard<std::mutex> lock(scopes.mutex);
  if (scopes.live.empty()) return true;
  std::set<std::string>& swept = InputScopes::swept(scopes.live.back());
  if (swept.size() >= most_remembered) swept.clear();
  return swept.insert(std::filesystem::absolute(dir).lexically_normal().string()).second;
}

// Removes the `NAME.tmp.PID` files in `dir` left by writes whose process no longer exists (a
// killed run): they are never an output, and would otherwise stay.
void remove_stale_temporaries(const std::filesystem::path& dir) {
  if (!first_sweep_of(dir)) return;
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
  InputScopes& scopes = InputScopes::get();
  const std::lock_guard<std::mutex> lock(scopes.mutex);
  if (scopes.live.empty()) return;  // no command to protect it for
  auto& inputs = InputScopes::inputs(scopes.live.back());
  std::erase_if(inputs, [](const InputScope::Input& input) { return !still_at_its_path(input); });
  for (const auto& input : inputs)
    if (input.device == st.st_dev && input.inode == st.st_ino && input.path == where) return;  // held once
  inputs.push_back({where, static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)});
}

InputScope::InputScope() {
  InputScopes& scopes = InputScopes::get();
  const std::lock_guard<std::mutex> lock(scopes.mutex);
  scopes.live.push_back(this);
}

InputScope::~InputScope() {
  InputScopes& scopes = InputScopes::get();
  const std::lock_guard<std::mutex> lock(scopes.mutex);
  std::erase(scopes.live, this);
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
  if (::lstat(path.c_str(), &st) != 0) return;  // a new file
  if (!S_ISREG(st.st_mode))
    throw Error("cannot write '" + path.string() + "': it exists and is not a regular file (a directory, device, " +
                "pipe or link); choose a file path");
  if (is_protected_input(st))
    throw Error("cannot write '" + path.string() + "': it is an input of this command and writing there would " +
                "destroy it; choose another output path");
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
