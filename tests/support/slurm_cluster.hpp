#pragma once
// A private single-node Slurm cluster for the tests: munged with its own key,
// socket and folders, slurmctld and slurmd with a generated slurm.conf on ports
// of their own, every file under `dir` in the build tree, nothing under /etc.
// The destructor stops the daemons, also when a test fails or throws.
#include <filesystem>
#include <string>

namespace macchia::test {

class PrivateSlurm {
public:
  // Whether Debian's slurm-wlm and munge are installed (scripts/install-deps).
  static bool installed();
  // Starts the cluster in `dir` (emptied first) with `cpus` CPUs and `memoryMb`
  // of memory on its one node; waits until the node is idle. On failure,
  // `error()` says why (the daemons' logs quoted) and nothing is left running.
  PrivateSlurm(const std::filesystem::path& dir, int cpus, int memoryMb);
  ~PrivateSlurm();
  PrivateSlurm(const PrivateSlurm&) = delete;
  PrivateSlurm& operator=(const PrivateSlurm&) = delete;

  bool up() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  // "env SLURM_CONF=... " to put before sbatch, squeue, scontrol or macchia run.
  std::string envPrefix() const;
  const std::filesystem::path& conf() const { return conf_; }
  // Stops the daemons now (the destructor does it otherwise); idempotent.
  void stop();

private:
  void start(int cpus, int memoryMb);
  std::filesystem::path dir_, conf_, socket_;
  std::string error_;
  bool munge_ = false, slurm_ = false;
};

} // namespace macchia::test
