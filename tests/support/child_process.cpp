#include "tests/support/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace curbside::testing {

Result<std::unique_ptr<ChildProcess>> ChildProcess::spawn(const std::vector<std::string>& argv) {
  if (argv.empty()) return invalid_argument("ChildProcess::spawn: empty argv");
  if (access(argv[0].c_str(), X_OK) != 0) return not_found("ChildProcess::spawn: '" + argv[0] + "' is not executable");
  std::unique_ptr<ChildProcess> self(new ChildProcess());
  char tmpl[] = "/tmp/curbside-child-XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd < 0) return internal_error("ChildProcess::spawn: mkstemp failed");
  self->log_path_ = tmpl;

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fd, STDERR_FILENO);
  // Nothing else of ours crosses over: without this the child held the test's DDS sockets (seen
  // with `ss -uanp`), and kept their ports bound after the test's participant was gone.
  posix_spawn_file_actions_addclosefrom_np(&actions, STDERR_FILENO + 1);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = posix_spawn(&self->pid_, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fd);
  if (rc != 0) return internal_error("ChildProcess::spawn: posix_spawn failed for " + argv[0]);
  return self;
}

int ChildProcess::wait_for_exit(std::chrono::milliseconds timeout) {
  if (exited_) return exit_code_;
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exited_ = true;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return exit_code_;
    }
    if (std::chrono::steady_clock::now() > until) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
      exited_ = true;
      exit_code_ = -1;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool ChildProcess::send_signal(int signal) { return !exited_ && kill(pid_, signal) == 0; }

std::string ChildProcess::output() const {
  std::ifstream in(log_path_);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !exited_) {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  if (!log_path_.empty()) unlink(log_path_.c_str());
}

std::string build_binary(const std::string& name) { return std::string(CURBSIDE_BINARY_DIR) + "/bin/" + name; }

}  // namespace curbside::testing
