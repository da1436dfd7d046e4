// Running the mocaptopo command line from a test, as a user would.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace testing_cli {

struct CliRun {
  int exit_code;
  std::string out;  // stdout and stderr together
};

// A shell command's exit code and its stdout and stderr together.
inline CliRun Shell(const std::string& command_line) {
  const std::string command = "{ " + command_line + "\n} 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

inline CliRun Cli(const std::string& args) { return Shell(std::string(MOCAPTOPO_CLI) + " " + args); }

}  // namespace testing_cli
