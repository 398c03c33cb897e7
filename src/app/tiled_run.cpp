#include "app/tiled_run.hpp"

#include "app/child_process.hpp"
#include "geo/error.hpp"
#include "geo/files.hpp"
#include "io/json_file.hpp"
#include "io/output_bundle.hpp"
#include "pipeline/tile_build.hpp"
#include "scene/scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace macchia::app {

namespace tiled {
using json = nlohmann::ordered_json;

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Single quotes for sh: a path with any character in it stays one word.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string hostName() {
  char h[256] = {};
  return gethostname(h, sizeof h - 1) == 0 ? std::string(h) : std::string("?");
}

// What ended a task, in words.
std::string statusWords(int status) {
  if (status < 0) return "no record (it left the queue without one)";
  std::string s = "exit status " + std::to_string(status);
  if (status > 128) s += " (killed by signal " + std::to_string(status - 128) + ")";
  return s;
}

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

int finish(const Tracker& t, const std::string& engine, double seconds, bool quiet,
           const MergeRun& merge = {}) {
  json tasks = json::array();
  int failed = 0;
  double peak = 0;
  for (std::size_t k = 0; k < t.status.size(); ++k) {
    const auto r = readTaskRecord(t.job, t.plan.tasks[k].id);
    if (r) peak = std::max(peak, r->peakMb);
    tasks.push_back({{"id", t.plan.tasks[k].id},
                     {"status", t.status[k]},
                     {"attempts", t.attempts[k]},
                     {"wall_s", r ? r->wallS : 0.0},
                     {"peak_rss_mb", r ? r->peakMb : 0.0},
                     {"skipped", r ? r->skipped : false}});
    if (t.status[k] != 0) {
      ++failed;
      std::fprintf(stderr, "macchia: run: tile %s failed twice: %s; its log: %s\n",
                   t.plan.tasks[k].id.c_str(), statusWords(t.status[k]).c_str(), t.log(k).c_str());
    }
  }
  json j{{"engine", engine},
         {"tiles", t.status.size()},
         {"failed", failed},
         {"seconds", std::round(seconds * 100) / 100},
         {"largest_task_peak_rss_mb", peak},
         {"tasks", tasks}};
  if (merge.ran) {
    j["merge"] = {{"dir", merge.dir.string()},
                  {"status", merge.status},
                  {"seconds", std::round(merge.seconds * 100) / 100}};
    if (merge.status != 0)
      std::fprintf(stderr, "macchia: run: the merge failed: %s; its log: %s\n",
                   statusWords(merge.status).c_str(), (t.job / "logs" / "merge.log").c_str());
  }
  io::writeFileAtomic(t.job / "run.json", j.dump(1) + "\n");
  if (!quiet && failed == 0) {
    std::printf("ran %zu tiles of %s (%s) in %.1f s; the largest task's peak %.0f MB\n",
                t.status.size(), t.job.c_str(), engine.c_str(), seconds, peak);
    if (merge.ran && merge.status == 0)
      std::printf("merged them into %s/ in %.1f s\n", merge.dir.c_str(), merge.seconds);
  }
  return failed || merge.status ? 1 : 0;
}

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

JobPlan readJobPlan(const fs::path& job) {
  const fs::path p = job / "plan.json";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    throw InputError("run: " + job.string() + " holds no plan.json (make one with macchia plan)");
  const auto j = io::readJsonFile(p, "run");
  if (!j.is_object() || !j.contains("format") || j["format"] != "macchia-plan" ||
      !j.contains("version") || j["version"] != 2)
    throw InputError(p.string() + ": not a plan of this macchia (format macchia-plan, version 2 "
                                  "expected): run macchia plan again");
  JobPlan plan;
  plan.job = fs::absolute(job).lexically_normal();
  try {
    plan.scene = j.at("scene").get<std::string>();
    for (const auto& t : j.at("tiles")) {
      PlannedTask task;
      task.id = t.at("id").get<std::string>();
      task.command = t.at("command").get<std::vector<std::string>>();
      task.memoryMb = t.at("estimate").at("memory_mb").get<double>();
      if (task.id.find_first_not_of("t0123456789_") != std::string::npos)
        throw InputError(p.string() + ": tile id " + task.id + " is not t<row>_<col>");
      plan.tasks.push_back(std::move(task));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p.string() + ": a plan's key is missing or of another type (" + e.what() +
                     ")");
  }
  if (plan.tasks.empty()) throw InputError(p.string() + ": a plan of no tiles");
  return plan;
}

std::optional<TaskRecord> readTaskRecord(const fs::path& job, const std::string& id) {
  const fs::path p = job / "tasks" / (id + ".json");
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  try {
    const auto j = io::readJsonFile(p, "task record");
    TaskRecord r;
    r.status = j.at("exit_status").get<int>();
    r.wallS = j.at("wall_s").get<double>();
    r.peakMb = j.at("peak_rss_mb").get<double>();
    r.skipped = j.at("skipped").get<bool>();
    return r;
  } catch (const std::exception&) {
    return std::nullopt; // a damaged record is none: the task runs again
  }
}

int runTask(const fs::path& job, const std::string& tile, int index, int threads) {
  const JobPlan plan = readJobPlan(job);
  const PlannedTask* task = nullptr;
  if (!tile.empty()) {
    for (const auto& t : plan.tasks)
      if (t.id == tile) task = &t;
    if (!task) throw InputError("run-task: " + job.string() + "/plan.json holds no tile " + tile);
  } else {
    if (index < 0 || std::size_t(index) >= plan.tasks.size())
      throw InputError("run-task --index: 0.." + std::to_string(plan.tasks.size() - 1) +
                       " expected (the plan's tiles)");
    task = &plan.tasks[std::size_t(index)];
  }
  if (threads < 0 || threads > 4096) throw InputError("run-task --threads: 0..4096 expected");
  const fs::path tasks = plan.job / "tasks";
  fs::create_directories(tasks);
  fs::remove(tasks / (task->id + ".json"));
  // Where it runs, while it runs: what a user (or a test) kills.
  io::writeFileAtomic(tasks / (task->id + ".pid"),
                      std::to_string(::getpid()) + " " + tiled::hostName() + "\n");
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  bool skipped = false;
  {
    std::optional<tbb::global_control> limit;
    if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
    try {
      const Scene scene = loadScene(plan.scene);
      skipped = buildTile(scene, plan.job, task->id, plan.job / "tiles" / task->id, BuildOptions{})
                    .skipped;
    } catch (const InputError& e) {
      std::fprintf(stderr, "macchia: %s\n", e.what());
      status = 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "macchia: tile %s: %s\n", task->id.c_str(), e.what());
      status = 1;
    }
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  io::writeFileAtomic(tasks / (task->id + ".json"),
                      tiled::json{{"id", task->id},
                                  {"exit_status", status},
                                  {"wall_s", std::round(tiled::since(start) * 1000) / 1000},
                                  {"peak_rss_mb", std::round(double(u.ru_maxrss) / 102.4) / 10},
                                  {"skipped", skipped},
                                  {"host", tiled::hostName()},
                                  {"threads", threads}}
                              .dump(1) +
                          "\n");
  std::error_code ec;
  fs::remove(tasks / (task->id + ".pid"), ec);
  return status;
}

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
