#include "progress_line.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace clumpkit::cli {

ProgressLine::ProgressLine(bool quiet, std::chrono::seconds log_every)
    : quiet_(quiet), terminal_(::isatty(STDERR_FILENO) != 0), every_(log_every), start_(std::chrono::steady_clock::now()) {}

ProgressLine::~ProgressLine() { end(); }

void ProgressLine::show(const std::string& text) {
  if (quiet_) return;
  const std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (terminal_) {
    std::cerr << "\r  " << text << "   " << std::flush;
    drawn_ = true;
    return;
  }
  if (logged_ && now - last_ < every_) return;
  if (!logged_ && now - start_ < std::chrono::seconds(2)) return;  // work that ends at once logs nothing
  const long elapsed = std::lround(std::chrono::duration<double>(now - start_).count());
  std::cerr << fmt::format("[{}] {}\n", human_duration(static_cast<double>(elapsed)), text) << std::flush;
  logged_ = true;
  last_ = now;
}

void ProgressLine::say(const std::string& text) {
  if (quiet_) return;
  const std::lock_guard lock(mutex_);
  std::cerr << (drawn_ ? "\r\033[K" : "") << text << "\n" << std::flush;
  drawn_ = false;
}

void ProgressLine::clear() {
  const std::lock_guard lock(mutex_);
  if (drawn_) std::cerr << "\r\033[K" << std::flush;
  drawn_ = false;
}

void ProgressLine::out(const std::string& text) {
  clear();
  fmt::print("{}\n", text);
}

void ProgressLine::end() {
  const std::lock_guard lock(mutex_);
  if (drawn_) std::cerr << "\n" << std::flush;
  drawn_ = false;
}

double eta_seconds(double done, double total, double wall) {
  return done > 0 ? wall * std::max(0.0, total - done) / done : NAN;
}

std::string human_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "unknown";
  if (s < 100) return fmt::format("{:.0f} s", s);
  if (s < 6000) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

}  // namespace clumpkit::cli
