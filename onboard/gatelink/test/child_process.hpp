// SPDX-License-Identifier: MIT
// Test helper: a child process (the gate emulator, candump) with its stdin and stdout on pipes.
// Owns the child: the destructor kills it (SIGKILL) and reaps it. Not thread-safe.
#pragma once

#include <string>
#include <vector>

#include "airdock/time.hpp"

namespace airdock::gatelink::test {

class ChildProcess {
 public:
  // Starts argv[0] with the arguments; stdout_path non-empty: stdout goes to that file instead of
  // the pipe. Returns false (and pid() < 0) when the program cannot be started.
  bool start(const std::vector<std::string>& argv, const std::string& stdout_path = "");
  ~ChildProcess();
  // Writes one line (a newline is added) to the child's stdin.
  bool send_line(const std::string& line);
  // Reads stdout lines until one starts with prefix (returned) or timeout_us passes ("" then).
  std::string wait_line(const std::string& prefix, micros_t timeout_us);
  void stop();           // SIGSTOP: the child falls silent without closing anything
  void resume();         // SIGCONT
  int terminate();       // SIGTERM, wait; returns the exit status (or -signal)
  int terminate_wait();  // waits for a child that ends by itself; returns its exit status
  // True once the child has ended (non-blocking; reaps it; exit_status() then holds its status).
  bool exited();
  int exit_status() const { return exit_status_; }
  int pid() const { return pid_; }

 private:
  int pid_ = -1;
  int in_fd_ = -1;
  int out_fd_ = -1;
  std::string buf_;
  int exit_status_ = -1;
};

}  // namespace airdock::gatelink::test
