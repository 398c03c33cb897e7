// `macchia run JOB --engine local|slurm`: the tiles of a plan as tasks, here or
// as one Slurm job array; `macchia run-task JOB --index K`: one task, as the
// job array's script runs it (app/tiled_run.hpp, docs/tiling.md).
#include "app/commands.hpp"
#include "app/tiled_merge.hpp"
#include "app/tiled_run.hpp"

#include <cstdio>

namespace macchia::app {

void addRunCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "run", "Build the tiles of a plan (macchia plan -o JOB): here, N at a time, or as one Slurm "
             "job array; failed tiles run once more, built tiles are skipped (docs/tiling.md)");
  auto job = std::make_shared<std::string>();
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("JOB", *job, "The plan's job folder")->required();
  cmd->add_option("--engine", o->engine, "local (here) or slurm (sbatch, one job array)")
      ->check(CLI::IsMember({"local", "slurm"}));
  cmd->add_option("-j,--jobs", o->jobs, "local: tasks at once, 1..1024 (default 1)");
  cmd->add_option("--threads", o->threads,
                  "local: threads per task, 0..4096 (default 0: the machine's over -j)");
  cmd->add_option("--partition", o->partition, "slurm: the partition (sbatch --partition)");
  cmd->add_option("--account", o->account, "slurm: the account (sbatch --account)");
  cmd->add_option("--time", o->time, "slurm: a task's time limit (sbatch --time, e.g. 2:00:00)");
  cmd->add_option("--mem", o->mem,
                  "slurm: a task's memory (sbatch --mem, e.g. 4G; default: the plan's largest "
                  "estimate x 1.5 and 256 MB)");
  cmd->add_option("--cpus-per-task", o->cpusPerTask, "slurm: CPUs per task, 1..1024 (default 2)");
  cmd->add_flag("--dry-run", o->dryRun,
                "Print what would run (slurm: the sbatch script) and run nothing");
  cmd->add_option(
      "--merge-to", o->mergeTo,
      "Where the merge writes the island once every tile is built (default JOB/island)");
  cmd->add_flag("--no-merge", o->noMerge, "Build the tiles only");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress or summary");
  cmd->callback([=, &exitCode] { exitCode = runJob(*job, *o); });

  auto* merge = app.add_subcommand(
      "merge", "One island out of a run's tiles (macchia run JOB): GDAL VRT mosaics of the "
               "rasters and OGR union layers of the plants, buildings and roads over the tiles' "
               "own files, the global pass's coast and report.json with the island's figures");
  auto mergeJobDir = std::make_shared<std::string>();
  auto mergeOut = std::make_shared<std::string>();
  auto mergeForce = std::make_shared<bool>(false);
  auto mergeQuiet = std::make_shared<bool>(false);
  merge->add_option("JOB", *mergeJobDir, "The plan's job folder, its tiles built")->required();
  merge->add_option("-o,--output", *mergeOut, "The merged island's folder")->required();
  merge->add_flag("--force", *mergeForce, "Replace OUT even when it is not a merge");
  merge->add_flag("-q,--quiet", *mergeQuiet, "No summary");
  merge->callback([=, &exitCode] {
    const MergeResult r = mergeJob(*mergeJobDir, *mergeOut, *mergeForce);
    if (!*mergeQuiet) {
      std::printf("merged %zu tiles into %s/\n", r.tiles, r.dir.c_str());
      for (const auto& f : r.files)
        std::printf("  %s\n", f.c_str());
    }
    exitCode = 0;
  });

  auto* task = app.add_subcommand(
      "run-task", "One task of a plan: build its tile and record its exit status, wall time and "
                  "peak memory in JOB/tasks/ID.json (what macchia run and its job array run)");
  auto taskJob = std::make_shared<std::string>();
  auto tile = std::make_shared<std::string>();
  auto index = std::make_shared<int>(-1);
  auto threads = std::make_shared<int>(0);
  task->add_option("JOB", *taskJob, "The plan's job folder")->required();
  auto* byTile = task->add_option("--tile", *tile, "The tile's id (plan.json tiles)");
  task->add_option("--index", *index, "The tile's place in plan.json tiles, from 0")
      ->excludes(byTile);
  task->add_option("--threads", *threads, "Threads, 0..4096 (0: the machine's)");
  task->callback([=, &exitCode] {
    if (tile->empty() && *index < 0)
      throw CLI::ValidationError("run-task", "give --tile ID or --index K");
    exitCode = runTask(*taskJob, *tile, *index, *threads);
  });
}

} // namespace macchia::app
