// `macchia run JOB` (issue 38, docs/tiling.md): a plan's tiles as tasks, here
// and as a job array on a private one-node Slurm cluster, with the same tiles
// byte for byte; a task killed mid-run is run again and changes nothing.
#include "support/slurm_cluster.hpp"
#include "support/test_support.hpp"

#include <chrono>
#include <csignal>
#include <fstream>
#include <future>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <ogrsf_frmts.h>
#include <thread>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

// A 4-tile plan of the light sample.
fs::path planFourTiles(const fs::path& dir) {
  return test::fourTileSampleJob(dir, false);
}

// The bytes of what a tile's bundle draws, by tile and file.
std::map<std::string, std::string> tileFiles(const fs::path& job) {
  std::map<std::string, std::string> out;
  for (const auto& t : fs::directory_iterator(job / "tiles"))
    for (const char* f : {"plants.bin", "grass.bin", "terrain.glb", "scene.glb", "buildings.bin"})
      out[t.path().filename().string() + "/" + f] = test::readFile(t.path() / f);
  return out;
}

// Kills the job's first task (SIGKILL) as soon as it has started; false when
// it never did within 30 s.
bool killFirstTaskWhenItStarts(const fs::path& job) {
  long pid = 0;
  for (int i = 0; i < 1500 && pid == 0; ++i) {
    std::ifstream(job / "tasks" / "t00_00.pid") >> pid;
    if (pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pid > 0 && ::kill(pid_t(pid), SIGKILL) == 0;
}

nlohmann::json runJson(const fs::path& job) {
  return nlohmann::json::parse(test::readFile(job / "run.json"));
}

} // namespace

TEST(TileRun, localEngineBuildsEveryTileAndRunsAKilledTaskAgainToTheSameTiles) {
  const fs::path dir = test::freshDir("tile_run_local");
  const fs::path job = planFourTiles(dir);
  const auto r = test::runMacchia({"run", job.string(), "--engine", "local", "-j", "2", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto first = runJson(job);
  EXPECT_EQ(first["tiles"], 4);
  EXPECT_EQ(first["failed"], 0);
  for (const auto& t : first["tasks"]) {
    EXPECT_EQ(t["status"], 0) << t;
    EXPECT_GT(t["wall_s"].get<double>(), 0) << t;
    EXPECT_GT(t["peak_rss_mb"].get<double>(), 10) << t;
    EXPECT_FALSE(t["skipped"].get<bool>()) << t;
  }
  const auto files = tileFiles(job);
  ASSERT_EQ(files.size(), 20u);
  EXPECT_EQ(first["merge"]["status"], 0); // once every tile is built
  EXPECT_TRUE(fs::is_regular_file(job / "island" / "dem_local.vrt"));

  // One island out: the mosaics are the island's grids cell for cell, the
  // union layer holds every tile's plants.
  const fs::path island = dir / "island";
  const auto m = test::runMacchia({"merge", job.string(), "-o", island.string(), "-q"});
  ASSERT_EQ(m.exitCode, 0) << m.err;
  for (const char* vrt : {"dem_local.vrt", "plants.vrt"}) // relative: the folders move together
    EXPECT_EQ(test::readFile(island / vrt).find(job.string()), std::string::npos) << vrt;
  GDALAllRegister();
  for (const char* name : {"dem_local", "sea_mask", "classes", "shore_distance"}) {
    std::unique_ptr<GDALDataset> vrt(GDALDataset::Open(
        (island / (std::string(name) + ".vrt")).c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
    std::unique_ptr<GDALDataset> whole(
        GDALDataset::Open((job / "global" / (std::string(name) + ".tif")).c_str(), GDAL_OF_RASTER));
    ASSERT_TRUE(vrt && whole) << name;
    ASSERT_NE(vrt->GetSpatialRef(), nullptr) << name;
    ASSERT_EQ(vrt->GetRasterXSize(), whole->GetRasterXSize()) << name;
    ASSERT_EQ(vrt->GetRasterYSize(), whole->GetRasterYSize()) << name;
    double a[6], b[6];
    vrt->GetGeoTransform(a);
    whole->GetGeoTransform(b);
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(a[i], b[i], 1e-6) << name << " " << i;
    const int w = vrt->GetRasterXSize(), h = vrt->GetRasterYSize();
    std::vector<double> va(std::size_t(w) * h), vb(va.size());
    ASSERT_EQ(
        vrt->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, va.data(), w, h, GDT_Float64, 0, 0),
        CE_None);
    ASSERT_EQ(
        whole->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, vb.data(), w, h, GDT_Float64, 0, 0),
        CE_None);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < va.size(); ++i)
      differ += !(va[i] == vb[i] || (std::isnan(va[i]) && std::isnan(vb[i])));
    EXPECT_EQ(differ, 0u) << name;
  }
  {
    std::unique_ptr<GDALDataset> v(
        GDALDataset::Open((island / "plants.vrt").c_str(), GDAL_OF_VECTOR));
    ASSERT_TRUE(v);
    OGRLayer* layer = v->GetLayerByName("plants");
    ASSERT_NE(layer, nullptr);
    const auto report = nlohmann::json::parse(test::readFile(island / "report.json"));
    EXPECT_EQ(report["merged"]["tiles"], 4);
    std::int64_t plants = 0; // the high cover (report "plants" counts grass too)
    for (const auto& [name, d] : report["scatter"]["density"].items())
      plants += report["plants"][name].get<std::int64_t>();
    EXPECT_GT(plants, 10000);
    EXPECT_EQ(layer->GetFeatureCount(), plants);
    EXPECT_NE(layer->GetSpatialRef(), nullptr);
  }

  // Again: every tile is there, built from the same inputs.
  ASSERT_EQ(test::runMacchia({"run", job.string(), "-q"}).exitCode, 0);
  for (const auto& t : runJson(job)["tasks"])
    EXPECT_TRUE(t["skipped"].get<bool>()) << t;

  // From scratch, with the first task killed as soon as it runs: it fails,
  // runs once more, and the tiles are the same bytes.
  fs::remove_all(job / "tiles");
  const auto early = test::runMacchia({"merge", job.string(), "-o", (dir / "early").string()});
  EXPECT_EQ(early.exitCode, 2);
  EXPECT_NE(early.err.find("4 of 4 tiles are not built"), std::string::npos) << early.err;
  auto run = std::async(std::launch::async, [&] {
    return test::runMacchia({"run", job.string(), "--engine", "local", "-j", "1", "-q"});
  });
  ASSERT_TRUE(killFirstTaskWhenItStarts(job)) << "the first task never started";
  const auto resumed = run.get();
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  const auto again = runJson(job);
  EXPECT_EQ(again["tasks"][0]["attempts"], 2) << again;
  EXPECT_EQ(again["tasks"][1]["attempts"], 1) << again;
  EXPECT_TRUE(tileFiles(job) == files);

  // Bad input: exit 2, naming what is wrong.
  const auto none = test::runMacchia({"run", (dir / "nothing").string()});
  EXPECT_EQ(none.exitCode, 2);
  EXPECT_NE(none.err.find("no plan.json"), std::string::npos) << none.err;
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"-j", "0"},
                                              {"--engine", "pbs"},
                                              {"--mem", "4G; rm -rf /"},
                                              {"--partition", "a b"},
                                              {"--time", "soon"}}) {
    std::vector<std::string> args{"run", job.string(), "--engine", "slurm", "--dry-run"};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto b = test::runMacchia(args);
    EXPECT_EQ(b.exitCode, 2) << bad[0] << " " << bad[1];
    EXPECT_NE(b.err.find(bad[0]), std::string::npos) << b.err;
  }
  // No Slurm on PATH: exit 2, saying what is missing.
  const auto noSlurm = test::runMacchiaUnder("env PATH=/nonexistent ",
                                             {"run", job.string(), "--engine", "slurm", "-q"});
  EXPECT_EQ(noSlurm.exitCode, 2);
  EXPECT_NE(noSlurm.err.find("cannot run sbatch"), std::string::npos) << noSlurm.err;
  const auto badTask = test::runMacchia({"run-task", job.string(), "--index", "9"});
  EXPECT_EQ(badTask.exitCode, 2);
  EXPECT_NE(badTask.err.find("0..3"), std::string::npos) << badTask.err;
}

TEST(TileRun, slurmEngineRunsThePlanAsAJobArrayToTheLocalEnginesTiles) {
  if (!test::PrivateSlurm::installed())
    GTEST_SKIP() << "slurm-wlm and munge are not installed (scripts/install-deps installs them)";
  const fs::path dir = test::freshDir("tile_run_slurm");
  const fs::path local = planFourTiles(dir / "local");
  ASSERT_EQ(test::runMacchia({"run", local.string(), "-j", "2", "-q"}).exitCode, 0);
  const fs::path job = planFourTiles(dir / "slurm");
  const auto dry = test::runMacchia({"run", job.string(), "--engine", "slurm", "--dry-run",
                                     "--partition", "debug", "--time", "30"});
  ASSERT_EQ(dry.exitCode, 0) << dry.err;
  for (const char* line : {"#SBATCH --array=0-3", "#SBATCH --partition=debug", "#SBATCH --time=30",
                           "run-task", "--index \"$SLURM_ARRAY_TASK_ID\""})
    EXPECT_NE(dry.out.find(line), std::string::npos) << line << "\n" << dry.out;
  EXPECT_FALSE(fs::exists(job / "tiles"));

  // A short folder: munge's socket path must stay under 108 bytes.
  test::PrivateSlurm cluster(fs::path(MACCHIA_TEST_ROOT) / "slurm_run", 2, 4000);
  ASSERT_TRUE(cluster.up()) << cluster.error();
  const auto r =
      test::runMacchiaUnder(cluster.envPrefix(), {"run", job.string(), "--engine", "slurm",
                                                  "--cpus-per-task", "1", "--mem", "1500M", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto ran = runJson(job);
  EXPECT_EQ(ran["engine"], "slurm");
  EXPECT_EQ(ran["failed"], 0);
  for (const auto& t : ran["tasks"]) {
    EXPECT_EQ(t["status"], 0) << t;
    EXPECT_GT(t["peak_rss_mb"].get<double>(), 10) << t;
  }
  for (int k = 0; k < 4; ++k)
    EXPECT_TRUE(fs::exists(job / "logs" / ("task_" + std::to_string(k) + ".log"))) << k;
  EXPECT_TRUE(tileFiles(job) == tileFiles(local));
  // The merge ran as a job of its own once the tiles were built.
  EXPECT_EQ(ran["merge"]["status"], 0) << ran;
  const auto merged = nlohmann::json::parse(test::readFile(job / "island" / "report.json"));
  const auto mergedHere = nlohmann::json::parse(test::readFile(local / "island" / "report.json"));
  EXPECT_EQ(merged["plants"], mergedHere["plants"]);
  EXPECT_TRUE(fs::exists(job / "logs" / "merge.log"));

  // A task killed under Slurm leaves no record: its exit comes from scontrol,
  // it is submitted once more, and the tiles are the same bytes.
  const auto files = tileFiles(job);
  fs::remove_all(job / "tiles");
  auto run = std::async(std::launch::async, [&] {
    return test::runMacchiaUnder(cluster.envPrefix(),
                                 {"run", job.string(), "--engine", "slurm", "--cpus-per-task", "1",
                                  "--mem", "1500M", "--no-merge", "-q"});
  });
  ASSERT_TRUE(killFirstTaskWhenItStarts(job)) << "the first task never started";
  const auto resumed = run.get();
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  const auto again = runJson(job);
  EXPECT_EQ(again["tasks"][0]["attempts"], 2) << again;
  EXPECT_TRUE(tileFiles(job) == files);
}
