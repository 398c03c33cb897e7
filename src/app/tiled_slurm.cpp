// `macchia run --engine slurm`: the plan's tasks as one sbatch job array,
// followed with squeue; the merge as a job of its own.
#include "app/child_process.hpp"
#include "app/tiled_engine.hpp"
#include "geo/error.hpp"
#include "geo/files.hpp"
#include "io/output_bundle.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <thread>

namespace macchia::app {

namespace tiled {

// squeue's view of an array: task index -> state, for the tasks still queued.
std::map<std::size_t, std::string> queued(const std::string& id, const fs::path& scratch) {
  std::map<std::size_t, std::string> out;
  const Captured q = runCaptured({"squeue", "-h", "-r", "-j", id, "-o", "%K %T"}, scratch);
  if (q.status != 0) return out; // a job the controller forgot has ended
  std::size_t at = 0;
  while (at < q.out.size()) {
    const std::size_t end = std::min(q.out.find('\n', at), q.out.size());
    const std::string row = q.out.substr(at, end - at);
    at = end + 1;
    std::size_t k = 0;
    char state[64] = {};
    if (std::sscanf(row.c_str(), "%zu %63s", &k, state) == 2) out[k] = state;
  }
  return out;
}

// Whether a (non-array) job is still pending or running.
bool stillQueued(const std::string& id, const fs::path& scratch) {
  const Captured q = runCaptured({"squeue", "-h", "-j", id, "-o", "%T"}, scratch);
  return q.status == 0 && q.out.find_first_not_of(" \n") != std::string::npos;
}

// Slurm's exit code of a task that left no record (killed, out of memory or time).
int slurmExit(const std::string& id, std::size_t k, const fs::path& scratch) {
  const Captured s =
      runCaptured({"scontrol", "show", "job", id + "_" + std::to_string(k)}, scratch);
  static const std::regex code("ExitCode=([0-9]+):([0-9]+)");
  std::smatch m;
  if (s.status != 0 || !std::regex_search(s.out, m, code)) return -1;
  const int a = std::stoi(m[1]), b = std::stoi(m[2]);
  return b ? 128 + b : (a ? a : -1);
}

int runSlurm(const JobPlan& plan, const RunOptions& o) {
  const fs::path scratch = plan.job / "slurm";
  fs::create_directories(scratch);
  // Slurm is there before any record is touched (a missing sbatch is exit 2).
  if (const Captured v = runCaptured({"sbatch", "--version"}, scratch); v.status != 0)
    throw InputError("run --engine slurm: sbatch --version failed (" + statusWords(v.status) +
                     "): " + v.err);
  const std::string script = sbatchScript(plan, o);
  io::writeFileAtomic(scratch / "array.sh", script);
  const auto start = std::chrono::steady_clock::now();
  Tracker t(plan, plan.job);
  t.log = [&](std::size_t k) { return plan.job / "logs" / ("task_" + std::to_string(k) + ".log"); };
  std::vector<std::size_t> submit;
  for (std::size_t k = 0; k < plan.tasks.size(); ++k)
    submit.push_back(k);
  RunProgress line(o.quiet);
  while (!submit.empty()) {
    std::string list;
    for (const std::size_t k : submit) {
      t.startAgain(k);
      list += (list.empty() ? "" : ",") + std::to_string(k);
    }
    const Captured s = runCaptured(
        {"sbatch", "--parsable", "--array=" + list, (scratch / "array.sh").string()}, scratch);
    if (s.status != 0)
      throw InputError("run: sbatch refused the job array (" + statusWords(s.status) +
                       "): " + s.err);
    const std::string id = s.out.substr(0, s.out.find_first_of(";\n"));
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
      throw InputError("run: sbatch answered no job id: " + s.out);
    std::vector<std::size_t> waiting = submit;
    submit.clear();
    while (!waiting.empty()) {
      const auto q = queued(id, scratch);
      std::size_t runningNow = 0;
      for (const auto& [k, state] : q)
        runningNow += state == "RUNNING";
      for (auto it = waiting.begin(); it != waiting.end();) {
        if (q.count(*it)) {
          ++it;
          continue;
        }
        const std::size_t k = *it;
        it = waiting.erase(it);
        t.ended(k, -1);
        if (t.status[k] == -1) t.status[k] = slurmExit(id, k, scratch);
        if (t.status[k] != 0 && t.attempts[k] < 2) submit.push_back(k); // once more
      }
      line.show(t.done(), runningNow, t.failedFinally(), plan.tasks.size(),
                t.left(std::max<std::size_t>(1, runningNow)));
      if (!waiting.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  }
  line.end();
  // The merge as a job of its own, once every tile is built; it writes its exit
  // status where run reads it (no accounting needed).
  const MergeRun merge = mergeWhenBuilt(t, o, [&](const fs::path& dir) {
    const fs::path status = plan.job / "tasks" / "merge.status";
    std::error_code ec;
    fs::remove(status, ec);
    std::string sh = "#!/bin/sh\n#SBATCH --job-name=macchia-merge\n#SBATCH --cpus-per-task=1\n"
                     "#SBATCH --mem=2000M\n";
    if (!o.time.empty()) sh += "#SBATCH --time=" + o.time + "\n";
    if (!o.partition.empty()) sh += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.account.empty()) sh += "#SBATCH --account=" + o.account + "\n";
    sh += "#SBATCH --output=" + (plan.job / "logs" / "merge.log").string() + "\n";
    sh += quoted(macchiaProgram().string()) + " merge " + quoted(plan.job.string()) + " -o " +
          quoted(dir.string()) + " -q\ns=$?\necho $s > " + quoted(status.string()) + "\nexit $s\n";
    io::writeFileAtomic(scratch / "merge.sh", sh);
    const Captured s =
        runCaptured({"sbatch", "--parsable", (scratch / "merge.sh").string()}, scratch);
    if (s.status != 0)
      throw InputError("run: sbatch refused the merge job (" + statusWords(s.status) +
                       "): " + s.err);
    const std::string id = s.out.substr(0, s.out.find_first_of(";\n"));
    while (stillQueued(id, scratch))
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    try {
      return std::stoi(geo::readRegularFile(status.string(), 64, "run"));
    } catch (const std::exception&) {
      return -1; // no status: the job was killed before it could write one
    }
  });
  return finish(t, "slurm", since(start), o.quiet, merge);
}

} // namespace tiled

std::string sbatchScript(const JobPlan& plan, const RunOptions& o) {
  double most = 0;
  for (const auto& t : plan.tasks)
    most = std::max(most, t.memoryMb);
  // The estimate and room for the program itself, in whole 100 MB.
  const std::string mem =
      o.mem.empty()
          ? std::to_string(std::max(500, int(std::ceil((most * 1.5 + 256) / 100)) * 100)) + "M"
          : o.mem;
  std::string s = "#!/bin/sh\n";
  s += "#SBATCH --job-name=macchia-tiles\n";
  s += "#SBATCH --array=0-" + std::to_string(plan.tasks.size() - 1) + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpusPerTask) + "\n";
  s += "#SBATCH --mem=" + mem + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.account.empty()) s += "#SBATCH --account=" + o.account + "\n";
  s += "#SBATCH --output=" + (plan.job / "logs" / "task_%a.log").string() + "\n";
  s += "# Task K builds tile K of " + (plan.job / "plan.json").string() +
       " and records itself in tasks/ID.json.\n";
  s += "exec " + tiled::quoted(macchiaProgram().string()) + " run-task " +
       tiled::quoted(plan.job.string()) +
       " --index \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-1}\"\n";
  return s;
}

} // namespace macchia::app
