#pragma once
// Runs the study executables of <build>/bin as child processes (posix_spawn),
// with stdout and stderr captured in files, for the tests of tests/studies.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace rover::test {

namespace fs = std::filesystem;

inline std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The scratch root of this test process (removed when the tests end, see
/// StudyExecutableTest.cpp).
inline fs::path scratchRoot() {
  return fs::temp_directory_path() / ("rover_studies_test_" + std::to_string(::getpid()));
}

/// A scratch directory unique to this test process.
inline fs::path scratch(const std::string& name) {
  const fs::path d = scratchRoot() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::string bin(const std::string& name) { return std::string(ROVER_BIN_DIR) + "/" + name; }

/// A child process; its stdout/stderr go to <log>.out / <log>.err.
class Child {
 public:
  /// Starts `argv` (argv[0] is the program path). `env` entries "K=V"
  /// replace or extend the environment.
  Child(const std::vector<std::string>& argv, const fs::path& log, const std::vector<std::string>& env = {})
      : out_(log.string() + ".out"), err_(log.string() + ".err") {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::vector<std::string> envs;
    for (char** e = environ; *e; ++e) {
      const std::string kv = *e;
      bool replaced = false;
      for (const auto& o : env) replaced = replaced || kv.substr(0, kv.find('=') + 1) == o.substr(0, o.find('=') + 1);
      if (!replaced) envs.push_back(kv);
    }
    envs.insert(envs.end(), env.begin(), env.end());
    std::vector<char*> envp;
    for (auto& e : envs) envp.push_back(e.data());
    envp.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], &fa, nullptr, args.data(), envp.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  pid_t pid() const { return pid_; }
  /// Exit status, or 128 + signal when killed; -1 if it never started.
  int wait() {
    if (pid_ <= 0) return -1;
    int st = 0;
    ::waitpid(pid_, &st, 0);
    waited_ = true;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  }
  void kill(int sig) { ::kill(pid_, sig); }
  std::string out() const { return readFile(out_); }
  std::string err() const { return readFile(err_); }

 private:
  std::string out_, err_;
  pid_t pid_ = -1;
  bool waited_ = false;
};

/// Runs to completion; returns the exit status and fills out/err.
inline int run(const std::vector<std::string>& argv, const fs::path& log, std::string* out = nullptr,
               std::string* err = nullptr, const std::vector<std::string>& env = {}) {
  Child c(argv, log, env);
  const int status = c.wait();
  if (out) *out = c.out();
  if (err) *err = c.err();
  return status;
}

/// The file without its last column (eval_time_s) on every line.
inline std::string withoutTiming(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + '\n';
  return out;
}

/// Number of '\n'-terminated lines in a file.
inline std::size_t completeLines(const fs::path& p) {
  const std::string t = readFile(p);
  std::size_t n = 0;
  for (char c : t) n += c == '\n';
  return n;
}

}  // namespace rover::test
