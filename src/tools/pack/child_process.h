#pragma once
// Runs a program as a child process (no shell), its stdout and stderr captured to files, and
// waits for it while a callback reports progress.
#include <functional>
#include <string>
#include <vector>

namespace folio::pack {

struct ChildResult {
  bool started = false;  // false: the program could not be run (not installed)
  bool stopped = false;  // on_wait asked to stop: the child was sent SIGTERM
  int exit_code = -1;    // exit status, or 128 + signal number
  std::string out;       // what it wrote to stdout
  std::string err;       // what it wrote to stderr
};

// argv[0] is looked up in PATH. on_wait runs about every 20 ms while the child runs; when it
// returns false the child is terminated (SIGTERM) and reaped.
ChildResult runChild(const std::vector<std::string>& argv, const std::string& scratch_dir,
                     const std::function<bool()>& on_wait = {});

// The line of a tool's stderr that says most about a failure: the last one mentioning an
// error, else the last non-empty one, else "".
std::string mainErrorLine(const std::string& err);

}  // namespace folio::pack
