// `macchia run --engine local`: the plan's tasks as processes here, N at a time.
#include "app/child_process.hpp"
#include "app/tiled_engine.hpp"

#include <map>
#include <thread>

namespace macchia::app::tiled {

int runLocal(const JobPlan& plan, const RunOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  Tracker t(plan, plan.job);
  t.log = [&](std::size_t k) { return plan.job / "logs" / (plan.tasks[k].id + ".log"); };
  const int threads =
      o.threads > 0 ? o.threads
                    : std::max(1, int(std::thread::hardware_concurrency()) / std::max(1, o.jobs));
  std::vector<std::size_t> queue;
  for (std::size_t k = 0; k < plan.tasks.size(); ++k)
    queue.push_back(k);
  std::map<pid_t, std::size_t> running;
  RunProgress line(o.quiet);
  const std::string program = macchiaProgram().string();
  while (!queue.empty() || !running.empty()) {
    while (int(running.size()) < o.jobs && !queue.empty()) {
      const std::size_t k = queue.front();
      queue.erase(queue.begin());
      t.startAgain(k);
      const pid_t pid = startProcess({program, "run-task", plan.job.string(), "--tile",
                                      plan.tasks[k].id, "--threads", std::to_string(threads)},
                                     plan.job / "logs" / (plan.tasks[k].id + ".log"));
      running.emplace(pid, k);
    }
    for (auto it = running.begin(); it != running.end();) {
      int st = 0;
      if (!processEnded(it->first, st)) {
        ++it;
        continue;
      }
      const std::size_t k = it->second;
      it = running.erase(it);
      t.ended(k, st);
      if (t.status[k] != 0 && t.attempts[k] < 2) queue.push_back(k); // once more
    }
    line.show(t.done(), running.size(), t.failedFinally(), plan.tasks.size(), t.left(o.jobs));
    if (!running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  line.end();
  // The merge is light (VRTs over the tiles' files): in its own process, as a
  // task is, with its log beside theirs.
  const MergeRun merge = mergeWhenBuilt(t, o, [&](const fs::path& dir) {
    return waitProcess(startProcess({program, "merge", plan.job.string(), "-o", dir.string(), "-q"},
                                    plan.job / "logs" / "merge.log"));
  });
  return finish(t, "local", since(start), o.quiet, merge);
}

} // namespace macchia::app::tiled
