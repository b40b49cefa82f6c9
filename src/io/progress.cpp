#include "frictionlab/progress.hpp"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace frictionlab {

Progress::Progress(std::string task, long total, Style style)
    : task_(std::move(task)),
      total_(total),
      enabled_(style == Style::tenths || ::isatty(STDERR_FILENO) == 1),
      style_(style),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::finish() {
  if (enabled_ && done_ > 0 && style_ == Style::terminal) std::fprintf(stderr, "\n");
  enabled_ = false;
}

void Progress::step(const std::string& what) {
  ++done_;
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double left = done_ > 0 ? elapsed / done_ * (total_ - done_) : 0.0;
  if (style_ == Style::tenths) {
    if (10 * done_ / std::max(total_, 1L) == 10 * (done_ - 1) / std::max(total_, 1L)) return;
    std::fprintf(stderr, "%s: %ld/%ld done, %.1f s elapsed, about %.1f s left\n", task_.c_str(), done_, total_,
                 elapsed, left);
    std::fflush(stderr);
    return;
  }
  std::fprintf(stderr, "\r%s: %ld/%ld done (%s), %.1f s elapsed, about %.1f s left\033[K", task_.c_str(), done_,
               total_, what.c_str(), elapsed, left);
  std::fflush(stderr);
}

}  // namespace frictionlab
