#pragma once
// Progress of a long command on stderr, as `plan` and `audit` show it. On a terminal one line
// redrawn in place on every update ("\r<what>  12.3 s"); otherwise (logs, CI, pipes) a plain
// line "progress: <stage>, <what>, 12.3 s" at most every few seconds, so short runs print none.
// Disabled (--quiet) it prints nothing. Not thread-safe: callers serialise updates.
#include <chrono>
#include <string>

namespace sightline::app {

class ProgressPrinter {
 public:
  enum class Mode { Off, Terminal, Lines };
  // Off when `quiet`, else Terminal or Lines by whether stderr is a terminal.
  static Mode mode_for(bool quiet);

  explicit ProgressPrinter(Mode mode);
  Mode mode() const { return mode_; }
  // The stage running now ("free space", "visibility"); named in the plain lines.
  void stage(const std::string& name);
  // What is done so far in the stage ("12 guards, coverage 80.0% of reachable").
  void update(const std::string& what);
  // Ends the redrawn line (on a terminal, if anything was drawn).
  void finish();

 private:
  double elapsed() const;
  Mode mode_;
  std::chrono::steady_clock::time_point start_;
  std::string stage_ = "load", last_;
  double printed_ = 0.0;
  bool drawn_ = false;
};

}  // namespace sightline::app
