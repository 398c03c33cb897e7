#pragma once
// `macchia run JOB` (issue 38, docs/tiling.md): the tiles of a plan as tasks,
// here (`--engine local`) or as one Slurm job array (`--engine slurm`), each
// task recording its exit status, wall time and peak memory in
// JOB/tasks/ID.json; failed tasks are run once more; a tile already built
// from the same inputs is skipped by its task.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace macchia::app {

struct PlannedTask {
  std::string id;
  std::vector<std::string> command; // macchia's arguments (plan.json "command")
  double memoryMb = 0;              // the plan's estimate
};

struct JobPlan {
  std::filesystem::path job;
  std::string scene;
  std::vector<PlannedTask> tasks;
};
// JOB/plan.json; throws InputError for a folder that holds no plan of this macchia.
JobPlan readJobPlan(const std::filesystem::path& job);

// JOB/tasks/ID.json: what a task's run-task wrote when it ended.
struct TaskRecord {
  int status = 0;
  double wallS = 0, peakMb = 0;
  bool skipped = false;
};
std::optional<TaskRecord> readTaskRecord(const std::filesystem::path& job, const std::string& id);

// `macchia run-task JOB --index K`: task K (or --tile ID) in this process,
// recorded; returns its exit status.
int runTask(const std::filesystem::path& job, const std::string& tile, int index, int threads);

struct RunOptions {
  std::string engine = "local";              // local | slurm
  int jobs = 1;                              // local: tasks at once
  int threads = 0;                           // local: threads a task (0: the machine's / jobs)
  std::string partition, account, time, mem; // slurm: sbatch's own values
  int cpusPerTask = 2;
  bool dryRun = false;
  bool quiet = false;
  // When every tile is built: `macchia merge JOB -o mergeTo` (here, or as a
  // Slurm job); empty: JOB/island. noMerge: the tiles only.
  std::string mergeTo;
  bool noMerge = false;
};

// The sbatch script of the job array (--dry-run prints it).
std::string sbatchScript(const JobPlan& plan, const RunOptions& o);

// Runs every task; returns 0 when every tile is built, 1 when a task failed
// twice (its tile, exit status and log named on stderr).
int runJob(const std::filesystem::path& job, const RunOptions& o);

} // namespace macchia::app
