// Progress of long work on a terminal (stderr); silent when stderr is not a tty.
// In tenths: one line per tenth of the work, whatever stderr is (rank 0 of an
// MPI job, whose stderr is a pipe to the launcher whether or not the launcher
// writes to a terminal; a Slurm log gets ten lines).
#pragma once

#include <chrono>
#include <string>

namespace frictionlab {

class Progress {
 public:
  enum class Style { terminal, tenths };
  Progress(std::string task, long total, Style style = Style::terminal);
  ~Progress();
  void step(const std::string& what);  // one unit done
  void finish();                       // ends the progress line (also done by the destructor)
  bool enabled() const { return enabled_; }

 private:
  std::string task_;
  long total_, done_ = 0;
  bool enabled_;
  Style style_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace frictionlab
