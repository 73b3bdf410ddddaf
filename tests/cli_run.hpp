#pragma once
// Runs the built `sightline` executable (SIGHTLINE_CLI) through the shell and captures output.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace sightline::test {

struct CliResult {
  int exit_code = -1;  // the process's exit status; 128+N when killed by signal N
  std::string output;  // what was captured (stdout or stderr, see run_cli)
};

// Single-quotes `s` for /bin/sh.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `sightline ARGS` under `timeout`, so a hang fails the test instead of stalling it.
// capture_stderr: capture stderr and discard stdout; otherwise capture stdout, drop stderr.
inline CliResult run_cli(const std::string& args, bool capture_stderr, int timeout_s = 60) {
  const std::string redirect = capture_stderr ? " 2>&1 >/dev/null" : " 2>/dev/null";
  const std::string cmd = "timeout " + std::to_string(timeout_s) + " " +
                          shell_quote(SIGHTLINE_CLI) + " " + args + redirect;
  CliResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = ::pclose(pipe);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.exit_code = 128 + WTERMSIG(status);
  return r;
}

}  // namespace sightline::test
