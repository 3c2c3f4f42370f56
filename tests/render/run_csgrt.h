// Running this build's csgrt command from a test: started with posix_spawn (with this process's
// environment), its standard streams from and to files, waited for.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

extern char** environ;

namespace csgrt::testing {

inline const std::string kCsgrtCommand = std::string(CSGRT_BINARY_DIR) + "/csgrt";

// Where the command's streams come from and go to; out and err are created or emptied.
struct CsgrtStreams {
  std::string in = "";  // empty: this process's stdin
  std::string out = "/dev/null", err = "/dev/null";
  std::string workingDir = "";  // empty: this process's
};

// Starts csgrt with args; its pid, or -1 when it cannot be started.
inline pid_t SpawnCsgrt(const std::vector<std::string>& args, const CsgrtStreams& streams = {}) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(kCsgrtCommand.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!streams.workingDir.empty())
    posix_spawn_file_actions_addchdir_np(&fa, streams.workingDir.c_str());
  if (!streams.in.empty())
    posix_spawn_file_actions_addopen(&fa, 0, streams.in.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, streams.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, streams.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  if (posix_spawn(&pid, kCsgrtCommand.c_str(), &fa, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// The exit status of a process SpawnCsgrt started, 1000 + the signal when one killed it, or -1
// when it was not started.
inline int WaitForExit(pid_t pid) {
  if (pid < 0) return -1;
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

}  // namespace csgrt::testing
