#pragma once
// Shared helpers for the test suite: temporary folders, running the CLI,
// comparing files. Paths to the sample and the binary come from CMake.
#include <filesystem>
#include <string>
#include <vector>

namespace macchia::test {

std::filesystem::path sourceDir();   // the repository's root
std::filesystem::path sampleDir();   // data_samples/haifa_carmel
std::filesystem::path sampleScene(); // .../scene.toml
std::filesystem::path macchiaExe();
// The sample built once per test run by the ctest fixture (tests/CMakeLists.txt):
// read it, never write into it (copy it first).
const std::filesystem::path& sampleBundle();
// The Monaco sample (data_samples/monaco_osm), built the same way.
const std::filesystem::path& monacoBundle();

// A fresh empty folder under the build tree, removed at process exit? No: kept
// for inspection after a failure; recreated on each call with the same name.
std::filesystem::path freshDir(const std::string& name);

// Two HSV classes (water / everything else): enough for scenes with an [image].
inline const char* kMinimalClasses =
    "\n[[classes]]\nname = \"sea\"\ncover = \"water\"\nhue = [150, 260]\nval = [0.0, 0.5]\n"
    "\n[[classes]]\nname = \"land\"\ncover = \"bare\"\n";

struct RunResult {
  int exitCode = -1;
  std::string out, err;
};
// Runs `macchia ARGS...` (arguments are shell-quoted).
RunResult runMacchia(const std::vector<std::string>& args);
// The same after `shellPrefix` (sh syntax, e.g. "trap '' XFSZ; exec prlimit --fsize=N ").
RunResult runMacchiaUnder(const std::string& shellPrefix, const std::vector<std::string>& args);
// Any program (a path, or a name looked up on PATH) the same way.
RunResult runProgram(const std::filesystem::path& exe, const std::vector<std::string>& args,
                     const std::string& shellPrefix = "");
// The shared libraries an executable names (readelf -d), one "(NEEDED)" line each.
std::string neededLibraries(const std::filesystem::path& exe);

std::string readFile(const std::filesystem::path& p);
void writeFile(const std::filesystem::path& p, const std::string& contents);
bool dirIsEmptyOrMissing(const std::filesystem::path& p);

// The sample scene as text with its input paths made absolute, so a copy can
// live anywhere. `light`: the same real data and rules cut to a 3.3 x 3.3 km
// block of the coast (43 % sea, the shore, the city, the Carmel's foot: every
// class, species and stage) with 128-pixel procedural textures; it builds in a
// quarter of the time, for tests that build a scene several times.
std::string sampleSceneText(bool light);
// The mediterranean preset's entries of one list, as its file writes them (every
// "[[textures]]" block, say): a scene that changes one entry gives the whole
// list (a list replaces the preset's).
std::string presetList(const std::string& header);
// Writes it as `dir`/scene.toml and returns that path.
std::filesystem::path writeSampleScene(const std::filesystem::path& dir, bool light);
// The light sample planned in 2 x 2 tiles (`plan --tile-km 2`) as `dir`/job and,
// with `run`, built and merged there (`run -j 2`: `dir`/job/island); returns
// the job. Fails the test on a non-zero exit.
std::filesystem::path fourTileSampleJob(const std::filesystem::path& dir, bool run);

// Writes `toml` as s.toml in a fresh folder `dirName` and loads it: the
// InputError's message, or "" when the scene is valid.
std::string sceneErrorOf(const std::string& toml, const std::string& dirName);
// The same for a scene on the sample's DEM plus `extra` (tables after [dem]).
std::string sceneErrorOnSampleDem(const std::string& extra, const std::string& dirName);

} // namespace macchia::test
