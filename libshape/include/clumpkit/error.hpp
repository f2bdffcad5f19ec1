#pragma once
// clumpkit::Error: what is wrong and what to do. The CLI prints "error: <what()>" and exits 1.
#include <stdexcept>
#include <string>

namespace clumpkit {

class Error : public std::runtime_error {
public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace clumpkit
