// SPDX-License-Identifier: Apache-2.0
#include "cli_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <functional>

namespace edgepose::test {

namespace {
std::vector<std::string> command_line(const std::vector<std::string>& args) {
  std::vector<std::string> argv;
  const std::string emulator = EDGEPOSE_CLI_EMULATOR;
  if (!emulator.empty()) argv.push_back(emulator);
  argv.emplace_back(EDGEPOSE_CLI);
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

// Runs the CLI until it exits or the deadline; SIGTERM once should_signal(elapsed ms) is true.
CliResult run_child(const std::vector<std::string>& args, int deadline_ms, const std::function<bool(long long)>& should_signal,
                    const std::string& cwd) {
  int out_pipe[2];
  int err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) return {};
  const std::vector<std::string> argv_strings = command_line(args);
  std::vector<char*> argv;
  for (const auto& a : argv_strings) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(out_pipe[0]);
    close(err_pipe[0]);
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);

  CliResult result;
  const auto t0 = std::chrono::steady_clock::now();
  bool signalled = false;
  bool out_open = true;
  bool err_open = true;
  while (out_open || err_open) {
    const auto elapsed =
        std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0).count();
    if (!signalled && should_signal(elapsed)) {
      kill(pid, SIGTERM);
      signalled = true;
    }
    if (elapsed >= deadline_ms) {
      kill(pid, SIGKILL);
      break;
    }
    pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
    poll(fds, 2, 20);
    char buf[4096];
    for (int i = 0; i < 2; ++i) {
      bool& open = i == 0 ? out_open : err_open;
      if (!open || (fds[i].revents & (POLLIN | POLLHUP)) == 0) continue;
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n <= 0) {
        open = false;
      } else {
        (i == 0 ? result.out : result.err).append(buf, static_cast<std::size_t>(n));
      }
    }
  }
  close(out_pipe[0]);
  close(err_pipe[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}
}  // namespace

CliResult run_cli(const std::vector<std::string>& args, int deadline_ms, int signal_after_ms, const std::string& cwd) {
  return run_child(args, deadline_ms, [&](long long ms) { return signal_after_ms >= 0 && ms >= signal_after_ms; }, cwd);
}

CliResult run_cli_until(const std::vector<std::string>& args, const std::atomic<bool>& terminate, int deadline_ms,
                        const std::string& cwd) {
  return run_child(args, deadline_ms, [&](long long) { return terminate.load(); }, cwd);
}

int line_count(const std::string& s) {
  int n = static_cast<int>(std::count(s.begin(), s.end(), '\n'));
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

}  // namespace edgepose::test
