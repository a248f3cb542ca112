// ChildProcess: runs another program of the build as a separate OS process, so integration tests
// exercise real DDS between processes. The child inherits the environment (loopback profile,
// test domain) and no file descriptor but stdin. Its stdout/stderr go to a file the test can read.
//   auto c = ChildProcess::spawn({bin + "/curbside-dds-probe", "echo", "--count", "10"});
//   int rc = c->wait_for_exit(std::chrono::seconds(30));   // -1 on timeout (then killed)
// Thread safety: one owner thread. The destructor kills a child that is still running.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"

namespace curbside::testing {

class ChildProcess {
 public:
  [[nodiscard]] static Result<std::unique_ptr<ChildProcess>> spawn(const std::vector<std::string>& argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Exit code, 128+signal if killed by a signal, or -1 if still running at the timeout (then it
  // is killed with SIGKILL).
  int wait_for_exit(std::chrono::milliseconds timeout);
  bool send_signal(int signal);
  std::string output() const;  // everything the child wrote to stdout and stderr so far
  pid_t pid() const noexcept { return pid_; }
  bool exited() const noexcept { return exited_; }  // wait_for_exit() has seen it end

 private:
  ChildProcess() = default;
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_code_ = 0;
  std::string log_path_;
};

// Path of a program built into the build tree's bin/ folder.
std::string build_binary(const std::string& name);

}  // namespace curbside::testing
