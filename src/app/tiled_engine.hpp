#pragma once
// Inside app/: what the engines of `macchia run` share (tiled_run.hpp): the
// tasks' states in a run, its progress line, its summary (run.json) and the
// merge once every tile is built.
#include "app/tiled_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>
#include <vector>

namespace macchia::app::tiled {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

double since(std::chrono::steady_clock::time_point t);
// Single quotes for sh: a path with any character in it stays one word.
std::string quoted(const std::string& s);
std::string hostName();
// What ended a task, in words.
std::string statusWords(int status);

// One line on stderr: redrawn in place on a terminal, on change otherwise.
class RunProgress {
public:
  explicit RunProgress(bool quiet)
      : quiet_(quiet)
      , tty_(isatty(2) != 0) {}
  void show(std::size_t done, std::size_t running, std::size_t failed, std::size_t total,
            double leftS) {
    if (quiet_) return;
    char line[200];
    std::snprintf(
        line, sizeof line, "run: %zu of %zu tiles done, %zu running, %zu failed%s", done, total,
        running, failed,
        leftS > 0 ? (", about " + std::to_string(int(std::ceil(leftS))) + " s left").c_str() : "");
    if (line == last_) return;
    last_ = line;
    std::fprintf(stderr, tty_ ? "\r%s\033[K" : "%s\n", line);
  }
  void end() {
    if (!quiet_ && tty_ && !last_.empty()) std::fprintf(stderr, "\n");
  }

private:
  bool quiet_, tty_;
  std::string last_;
};

// Where each task stands in a run.
struct Tracker {
  const JobPlan& plan;
  fs::path job;
  std::vector<int> attempts, status; // status: -2 not ended yet
  std::vector<double> wall;
  std::function<fs::path(std::size_t)> log; // task k's log
  explicit Tracker(const JobPlan& p, const fs::path& j)
      : plan(p)
      , job(j)
      , attempts(p.tasks.size(), 0)
      , status(p.tasks.size(), -2)
      , wall(p.tasks.size(), 0) {}
  std::size_t count(auto pred) const {
    return std::size_t(std::count_if(status.begin(), status.end(), pred));
  }
  std::size_t done() const {
    return count([](int s) { return s == 0; });
  }
  std::size_t failedFinally() const {
    std::size_t n = 0;
    for (std::size_t k = 0; k < status.size(); ++k)
      n += status[k] != 0 && status[k] != -2 && attempts[k] >= 2;
    return n;
  }
  // The mean task's time, times what is left over the slots.
  double left(std::size_t slots) const {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < wall.size(); ++k)
      if (status[k] == 0) sum += wall[k], ++n;
    if (n == 0) return 0;
    const std::size_t rest = status.size() - done();
    return sum / double(n) * std::ceil(double(rest) / double(std::max<std::size_t>(1, slots)));
  }
  // A task has ended: its record's status when it wrote one, else `fallback`.
  void ended(std::size_t k, int fallback) {
    const auto r = readTaskRecord(job, plan.tasks[k].id);
    status[k] = r ? r->status : fallback;
    wall[k] = r ? r->wallS : 0;
  }
  void startAgain(std::size_t k) {
    status[k] = -2;
    std::error_code ec;
    fs::remove(job / "tasks" / (plan.tasks[k].id + ".json"), ec);
    ++attempts[k];
  }
};

struct MergeRun {
  bool ran = false;
  int status = 0;
  double seconds = 0;
  fs::path dir;
};

// JOB/run.json and the failures named; returns run's exit status.
int finish(const Tracker& t, const std::string& engine, double seconds, bool quiet,
           const MergeRun& merge = {});

// The merge once every tile is built (unless --no-merge): `merge(dir)` runs
// it and answers its exit status.
template <class Merge> MergeRun mergeWhenBuilt(const Tracker& t, const RunOptions& o, Merge merge) {
  MergeRun m;
  if (o.noMerge || t.done() != t.plan.tasks.size()) return m;
  const auto start = std::chrono::steady_clock::now();
  m.ran = true;
  m.dir = o.mergeTo.empty() ? t.job / "island" : fs::absolute(o.mergeTo).lexically_normal();
  m.status = merge(m.dir);
  m.seconds = since(start);
  return m;
}

// The engines: every task of the plan, then the merge.
int runLocal(const JobPlan& plan, const RunOptions& o);
int runSlurm(const JobPlan& plan, const RunOptions& o);

} // namespace macchia::app::tiled
