#include "render/region_pager.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::render {

namespace {
// Horizontal distance from (x, y) to a region's square.
double distanceTo(const scatter::RegionGrid& g, int region, double x, double y) {
  const double x0 = g.x0(region % g.cols), y1 = g.y1(region / g.cols);
  const double dx = std::max({x0 - x, 0.0, x - (x0 + g.regionM)});
  const double dy = std::max({(y1 - g.regionM) - y, 0.0, y - y1});
  return std::hypot(dx, dy);
}
} // namespace

std::vector<int> RegionPager::near(const scatter::RegionGrid& g, double x, double y, double reach) {
  std::vector<int> out;
  const int c0 = std::max(0, int(std::floor((x - reach - g.xMinM) / g.regionM)));
  const int c1 = std::min(g.cols - 1, int(std::floor((x + reach - g.xMinM) / g.regionM)));
  const int r0 = std::max(0, int(std::floor((g.yMaxM - y - reach) / g.regionM)));
  const int r1 = std::min(g.rows - 1, int(std::floor((g.yMaxM - y + reach) / g.regionM)));
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c)
      if (distanceTo(g, r * g.cols + c, x, y) <= reach) out.push_back(r * g.cols + c);
  return out;
}

RegionPager::RegionPager(const scatter::RegionGrid& regions, double reachM, Loader load,
                         bool background)
    : regions_(regions)
    , reach_(reachM)
    , load_(std::move(load)) {
  if (background) worker_ = std::thread([this] { work(); });
}

RegionPager::~RegionPager() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void RegionPager::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    const int region = queue_.front();
    queue_.pop_front();
    ++busy_;
    lock.unlock();
    std::shared_ptr<const RegionCover> cover;
    std::exception_ptr error;
    try {
      cover = std::make_shared<const RegionCover>(load_(region));
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    --busy_;
    queued_.erase(region);
    if (error && !error_) error_ = error;
    if (cover) ready_[region] = std::move(cover);
    done_.notify_all();
  }
}

void RegionPager::collect() {
  std::map<int, std::shared_ptr<const RegionCover>> ready;
  {
    std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(error_);
    ready.swap(ready_);
  }
  for (auto& [region, cover] : ready)
    if (wanted_.count(region)) {
      resident_[region] = std::move(cover);
      ++loads_;
    }
}

std::vector<int> RegionPager::update(double x, double y) {
  std::vector<int> changed;
  const std::vector<int> want = near(regions_, x, y, reach_);
  // Keep what is still within the wider drop distance.
  std::set<int> keep(want.begin(), want.end());
  for (const auto& [region, cover] : resident_)
    if (distanceTo(regions_, region, x, y) <= 1.25 * reach_) keep.insert(region);
  for (auto it = resident_.begin(); it != resident_.end();)
    if (!keep.count(it->first)) {
      changed.push_back(it->first);
      it = resident_.erase(it);
      ++drops_;
    } else {
      ++it;
    }
  wanted_ = keep;
  std::vector<int> missing;
  for (int r : want)
    if (!resident_.count(r)) missing.push_back(r);
  if (!worker_.joinable()) {
    for (int r : missing) {
      resident_[r] = std::make_shared<const RegionCover>(load_(r));
      ++loads_;
      changed.push_back(r);
    }
  } else {
    {
      std::lock_guard lock(mutex_);
      // Nearest first: what the camera sees soonest.
      std::sort(missing.begin(), missing.end(), [&](int a, int b) {
        return distanceTo(regions_, a, x, y) < distanceTo(regions_, b, x, y);
      });
      std::erase_if(queue_, [&](int r) {
        if (keep.count(r)) return false;
        queued_.erase(r);
        return true;
      });
      for (int r : missing)
        if (!queued_.count(r) && !ready_.count(r)) {
          queue_.push_back(r);
          queued_.insert(r);
        }
    }
    wake_.notify_all();
    const auto before = resident_.size();
    collect();
    if (resident_.size() != before)
      for (int r : missing)
        if (resident_.count(r)) changed.push_back(r);
  }
  std::sort(changed.begin(), changed.end());
  return changed;
}

void RegionPager::wait() {
  if (!worker_.joinable()) return;
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return error_ || (queue_.empty() && busy_ == 0); });
  }
  collect();
}

PagerStats RegionPager::stats() const {
  PagerStats s;
  s.resident = int(resident_.size());
  for (const auto& [region, cover] : resident_)
    s.bytes += cover->bytes();
  {
    std::lock_guard lock(mutex_);
    s.pending = int(queue_.size()) + busy_;
  }
  s.loads = loads_;
  s.drops = drops_;
  return s;
}

} // namespace macchia::render
