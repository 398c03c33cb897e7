#pragma once
// Programs a tiled run starts: the tasks of the local engine, and Slurm's
// sbatch, squeue and scontrol. posix_spawn with the output to files, never a
// shell: arguments are passed as they are.
#include <filesystem>
#include <string>
#include <sys/types.h>
#include <vector>

namespace macchia::app {

// Starts argv (argv[0] a path, or a name looked up on PATH) with stdout and
// stderr appended to `log`; throws InputError when it cannot start.
pid_t startProcess(const std::vector<std::string>& argv, const std::filesystem::path& log);
// Waits for it: its exit status, or 128 + the signal that ended it.
int waitProcess(pid_t pid);
// Whether it has ended (its status in `status`), without waiting.
bool processEnded(pid_t pid, int& status);

struct Captured {
  int status = 0;
  std::string out, err;
};
// Runs argv to its end with stdout and stderr captured through files in
// `scratch` (a folder of the job).
Captured runCaptured(const std::vector<std::string>& argv, const std::filesystem::path& scratch);

// The `macchia` launcher beside this program.
std::filesystem::path macchiaProgram();

} // namespace macchia::app
