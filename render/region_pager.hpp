#pragma once
// Which regions' cover is in memory: those within reach of the camera, read
// on a background thread and dropped when the camera has moved away, so that
// resident memory follows the view distance, not the island. GL-free.
#include "scatter/cover_files.hpp"
#include "scatter/plants.hpp"

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace macchia::render {

struct RegionCover {
  std::vector<scatter::GrassInstance> grass;
  std::vector<scatter::PlacedPlant> plants;
  std::size_t bytes() const {
    return grass.size() * sizeof(scatter::GrassInstance) +
           plants.size() * sizeof(scatter::PlacedPlant);
  }
};

struct PagerStats {
  int resident = 0, pending = 0; // regions in memory, regions asked for and not yet read
  std::size_t bytes = 0;         // their cover's bytes
  std::size_t loads = 0, drops = 0;
};

class RegionPager {
public:
  using Loader = std::function<RegionCover(int region)>;
  // `reachM`: a region is wanted when its box is within this distance of the
  // camera (horizontally); it is dropped past reachM x 1.25 (no thrashing at
  // the edge). `background`: read on a worker thread (else inside update()).
  RegionPager(const scatter::RegionGrid& regions, double reachM, Loader load, bool background);
  ~RegionPager();
  RegionPager(const RegionPager&) = delete;
  RegionPager& operator=(const RegionPager&) = delete;
  // Asks for the regions near (x, y), drops the far ones, takes in what the
  // worker has read. Returns the regions that changed (loaded or dropped).
  std::vector<int> update(double x, double y);
  // Blocks until every wanted region is resident (offscreen renders).
  void wait();
  // The resident regions, in region order.
  const std::map<int, std::shared_ptr<const RegionCover>>& resident() const { return resident_; }
  PagerStats stats() const;
  void setReach(double reachM) { reach_ = reachM; }
  const scatter::RegionGrid& regions() const { return regions_; }
  // Regions whose box lies within `reach` of (x, y), in region order.
  static std::vector<int> near(const scatter::RegionGrid& g, double x, double y, double reach);

private:
  void work();
  void collect();
  scatter::RegionGrid regions_;
  double reach_;
  Loader load_;
  std::map<int, std::shared_ptr<const RegionCover>> resident_;
  std::set<int> wanted_;
  std::size_t loads_ = 0, drops_ = 0;
  // Shared with the worker.
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::deque<int> queue_;
  std::set<int> queued_;
  std::map<int, std::shared_ptr<const RegionCover>> ready_;
  std::exception_ptr error_;
  bool stop_ = false;
  int busy_ = 0;
  std::thread worker_;
};

} // namespace macchia::render
