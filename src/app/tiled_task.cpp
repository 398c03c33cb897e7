// The plan as run reads it, a task's record, and `macchia run-task`.
#include "app/tiled_engine.hpp"
#include "app/tiled_run.hpp"
#include "geo/error.hpp"
#include "io/json_file.hpp"
#include "io/output_bundle.hpp"
#include "pipeline/tile_build.hpp"
#include "scene/scene.hpp"

#include <cmath>
#include <cstdio>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace macchia::app {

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

} // namespace macchia::app
