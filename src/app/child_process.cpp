#include "app/child_process.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"

#include <cerrno>
#include <climits>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace macchia::app {

namespace {
pid_t spawn(const std::vector<std::string>& argv, const std::string& out, const std::string& err,
            int flags) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | flags, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | flags, 0644);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int e = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (e != 0)
    throw InputError(
        "cannot run " + argv[0] + ": " + std::strerror(e) +
        (argv[0].find('/') == std::string::npos ? " (is it installed, on PATH?)" : ""));
  return pid;
}

int statusOf(int w) {
  if (WIFEXITED(w)) return WEXITSTATUS(w);
  if (WIFSIGNALED(w)) return 128 + WTERMSIG(w);
  return 1;
}
} // namespace

pid_t startProcess(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  // Both streams into one log: O_APPEND keeps their writes whole and in order.
  return spawn(argv, log.string(), log.string(), O_APPEND);
}

int waitProcess(pid_t pid) {
  int w = 0;
  while (waitpid(pid, &w, 0) < 0)
    if (errno != EINTR) return 1;
  return statusOf(w);
}

bool processEnded(pid_t pid, int& status) {
  int w = 0;
  const pid_t r = waitpid(pid, &w, WNOHANG);
  if (r == 0) return false;
  status = r < 0 ? 1 : statusOf(w);
  return true;
}

Captured runCaptured(const std::vector<std::string>& argv, const std::filesystem::path& scratch) {
  const std::string base = (scratch / ("." + std::to_string(::getpid()) + "_run")).string();
  const std::string out = base + ".out", err = base + ".err";
  Captured c;
  c.status = waitProcess(spawn(argv, out, err, O_TRUNC));
  c.out = geo::readRegularFile(out, 64u << 20, "run");
  c.err = geo::readRegularFile(err, 64u << 20, "run");
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return c;
}

std::filesystem::path macchiaProgram() {
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) throw InputError("run: cannot find this program's own path (/proc/self/exe)");
  self[n] = '\0';
  return std::filesystem::path(self).parent_path() / "macchia";
}

} // namespace macchia::app
