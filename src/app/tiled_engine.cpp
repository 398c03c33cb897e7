#include "app/tiled_engine.hpp"

#include "app/tiled_run.hpp"
#include "io/json_file.hpp"
#include "io/output_bundle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace macchia::app::tiled {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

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

std::string statusWords(int status) {
  if (status < 0) return "no record (it left the queue without one)";
  std::string s = "exit status " + std::to_string(status);
  if (status > 128) s += " (killed by signal " + std::to_string(status - 128) + ")";
  return s;
}

int finish(const Tracker& t, const std::string& engine, double seconds, bool quiet,
           const MergeRun& merge) {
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

} // namespace macchia::app::tiled
