#pragma once
// clumpkit::Error: what is wrong and what to do. The CLI prints "error: <what()>" and exits 1.
#include <stdexcept>
#include <string>

namespace clumpkit {

class Error : public std::runtime_error {
public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Long work stopped because its caller asked (a stop hook returned true): not an error of the
// input, and nothing half-written is left behind.
class Stopped : public std::runtime_error {
public:
  explicit Stopped(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace clumpkit
