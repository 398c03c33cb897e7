#include "app/tiled_run.hpp"

#include "app/child_process.hpp"
#include "app/tiled_engine.hpp"
#include "geo/error.hpp"

#include <cstdio>
#include <regex>

namespace fs = std::filesystem;

namespace macchia::app {

int runJob(const fs::path& job, const RunOptions& o) {
  const JobPlan plan = readJobPlan(job);
  // Values that go into a script: checked to the letter.
  static const std::regex name("[A-Za-z0-9_.-]{1,64}"), mem("[0-9]{1,9}[KMGT]?"),
      time("[0-9][0-9:-]{0,15}");
  if (!o.partition.empty() && !std::regex_match(o.partition, name))
    throw InputError("run --partition: a Slurm partition name (letters, digits, _ . -) expected");
  if (!o.account.empty() && !std::regex_match(o.account, name))
    throw InputError("run --account: a Slurm account name (letters, digits, _ . -) expected");
  if (!o.mem.empty() && !std::regex_match(o.mem, mem))
    throw InputError("run --mem: a size as sbatch takes it (e.g. 4000M, 8G) expected");
  if (!o.time.empty() && !std::regex_match(o.time, time))
    throw InputError("run --time: a time as sbatch takes it (e.g. 90, 2:00:00, 1-12) expected");
  if (o.jobs < 1 || o.jobs > 1024) throw InputError("run -j: 1..1024 expected");
  if (o.cpusPerTask < 1 || o.cpusPerTask > 1024)
    throw InputError("run --cpus-per-task: 1..1024 expected");
  if (o.threads < 0 || o.threads > 4096) throw InputError("run --threads: 0..4096 expected");
  if (o.engine == "slurm" && o.dryRun) {
    std::fputs(sbatchScript(plan, o).c_str(), stdout);
    return 0;
  }
  if (o.dryRun) {
    for (const auto& t : plan.tasks)
      std::printf("%s run-task %s --tile %s\n", macchiaProgram().c_str(), plan.job.c_str(),
                  t.id.c_str());
    return 0;
  }
  fs::create_directories(plan.job / "logs");
  fs::create_directories(plan.job / "tasks");
  return o.engine == "slurm" ? tiled::runSlurm(plan, o) : tiled::runLocal(plan, o);
}

} // namespace macchia::app
