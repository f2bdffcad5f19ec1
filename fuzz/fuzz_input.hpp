#pragma once
// The bytes libFuzzer hands a harness, written to a file: every clumpkit reader takes a path,
// and the harnesses fuzz the readers as the commands call them (size check, UTF-8 check, parse).
// One file per harness and process, in $TMPDIR (or /tmp), rewritten in place at every input.
#include "clumpkit/error.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace clumpkit::fuzz {

inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path path = std::filesystem::path(tmp ? tmp : "/tmp") /
                                     ("clumpkit-fuzz-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                 static_cast<std::streamsize>(size));
  return path;
}

// A harness's body: the input written as the file `name` and read by `read`. A clumpkit::Error
// is the reader refusing the file; anything else (a crash, a sanitizer report, another
// exception) reaches libFuzzer as a defect.
template <class Read>
int read_as_file(const std::uint8_t* data, std::size_t size, const std::string& name, Read&& read) {
  const auto path = write_input(data, size, name);
  try {
    read(path);
  } catch (const clumpkit::Error&) {
  }
  return 0;
}

}  // namespace clumpkit::fuzz
