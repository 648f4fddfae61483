// SPDX-License-Identifier: MIT
#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "gatelink/transport.hpp"

namespace airdock::gatelink::test {

bool ChildProcess::start(const std::vector<std::string>& argv, const std::string& stdout_path) {
  int in_pipe[2];
  int out_pipe[2];
  if (::pipe2(in_pipe, O_CLOEXEC) != 0) return false;
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) return false;
  const pid_t pid = ::fork();
  if (pid < 0) return false;
  if (pid == 0) {
    ::dup2(in_pipe[0], 0);
    if (!stdout_path.empty()) {
      const int fd = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) ::dup2(fd, 1);
    } else {
      ::dup2(out_pipe[1], 1);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(in_pipe[0]);
  ::close(out_pipe[1]);
  pid_ = pid;
  in_fd_ = in_pipe[1];
  out_fd_ = out_pipe[0];
  ::signal(SIGPIPE, SIG_IGN);
  return true;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGCONT);
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  if (in_fd_ >= 0) ::close(in_fd_);
  if (out_fd_ >= 0) ::close(out_fd_);
}

bool ChildProcess::send_line(const std::string& line) {
  const std::string l = line + "\n";
  return ::write(in_fd_, l.data(), l.size()) == static_cast<ssize_t>(l.size());
}

std::string ChildProcess::wait_line(const std::string& prefix, micros_t timeout_us) {
  const micros_t end = monotonic_now_us() + timeout_us;
  for (;;) {
    for (std::size_t nl; (nl = buf_.find('\n')) != std::string::npos;) {
      std::string line = buf_.substr(0, nl);
      buf_.erase(0, nl + 1);
      if (line.rfind(prefix, 0) == 0) return line;
    }
    const micros_t left = end - monotonic_now_us();
    if (left <= 0) return "";
    pollfd p{out_fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>((left + 999) / 1000)) <= 0) continue;
    char tmp[512];
    const ssize_t n = ::read(out_fd_, tmp, sizeof tmp);
    if (n <= 0) return "";
    buf_.append(tmp, static_cast<std::size_t>(n));
  }
}

void ChildProcess::stop() {
  if (pid_ > 0) ::kill(pid_, SIGSTOP);
}
void ChildProcess::resume() {
  if (pid_ > 0) ::kill(pid_, SIGCONT);
}

int ChildProcess::terminate() {
  if (pid_ <= 0) return -1;
  ::kill(pid_, SIGCONT);
  ::kill(pid_, SIGTERM);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? -WTERMSIG(status) : -1;
}

}  // namespace airdock::gatelink::test

namespace airdock::gatelink::test {
bool ChildProcess::exited() {
  if (pid_ <= 0) return true;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
  pid_ = -1;
  exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return true;
}

int ChildProcess::terminate_wait() {
  if (pid_ <= 0) return -1;
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? -WTERMSIG(status) : -1;
}
}  // namespace airdock::gatelink::test
