// The private one-node Slurm cluster the tiled build's tests run on
// (tests/support/slurm_cluster.hpp): it starts from files in the build tree
// alone, runs a job array through sbatch with each task's exit status, and
// leaves no daemon behind.
#include "support/slurm_cluster.hpp"
#include "support/test_support.hpp"

#include <chrono>
#include <csignal>
#include <fstream>
#include <gtest/gtest.h>
#include <thread>

namespace fs = std::filesystem;
using namespace macchia;

TEST(PrivateSlurm, runsAJobArrayAndStopsItsDaemons) {
  if (!test::PrivateSlurm::installed())
    GTEST_SKIP() << "slurm-wlm and munge are not installed (scripts/install-deps installs them)";
  // A short folder: munge's socket path must stay under 108 bytes.
  const fs::path dir = fs::path(MACCHIA_TEST_ROOT) / "slurm";
  std::vector<long> pids;
  {
    test::PrivateSlurm cluster(dir, 2, 2000);
    ASSERT_TRUE(cluster.up()) << cluster.error();
    EXPECT_EQ(test::readFile(cluster.conf()).find("/etc/"), std::string::npos);
    const fs::path jobs = dir / "jobs";
    fs::create_directories(jobs);
    // Task 2 fails; every task writes its own exit status, as `macchia run`'s do.
    test::writeFile(jobs / "array.sh",
                    "#!/bin/bash\n#SBATCH --array=0-3\n#SBATCH --cpus-per-task=1\n"
                    "#SBATCH --mem=100M\n#SBATCH --output=" +
                        (jobs / "t_%a.log").string() +
                        "\n"
                        "s=0; [ \"$SLURM_ARRAY_TASK_ID\" = 2 ] && s=3\n"
                        "echo $s > " +
                        jobs.string() + "/t_$SLURM_ARRAY_TASK_ID.status\nexit $s\n");
    const auto sub = test::runProgram("sbatch", {"--parsable", (jobs / "array.sh").string()},
                                      cluster.envPrefix());
    ASSERT_EQ(sub.exitCode, 0) << sub.err;
    const std::string id = sub.out.substr(0, sub.out.find_first_of(";\n"));
    bool done = false;
    for (int i = 0; i < 600 && !done; ++i) {
      const auto q = test::runProgram("squeue", {"-h", "-j", id}, cluster.envPrefix());
      done = q.exitCode == 0 && q.out.empty();
      if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_TRUE(done) << "the array did not finish in 60 s";
    for (int t = 0; t < 4; ++t) {
      const fs::path st = jobs / ("t_" + std::to_string(t) + ".status");
      ASSERT_TRUE(fs::exists(st)) << st;
      EXPECT_EQ(std::stoi(test::readFile(st)), t == 2 ? 3 : 0) << t;
    }
    // Slurm's own record of the failed task.
    const auto show = test::runProgram("scontrol", {"show", "job", id + "_2"}, cluster.envPrefix());
    EXPECT_NE(show.out.find("ExitCode=3:0"), std::string::npos) << show.out;
    for (const char* f : {"run/slurmctld.pid", "run/slurmd.pid", "run/munged.pid"}) {
      long pid = 0;
      std::ifstream(dir / f) >> pid;
      pids.push_back(pid);
    }
  }
  for (const long pid : pids) {
    EXPECT_GT(pid, 0);
    EXPECT_NE(::kill(pid_t(pid), 0), 0) << "daemon " << pid << " still runs";
  }
}
