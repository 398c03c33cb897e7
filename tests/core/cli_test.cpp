// The command line a user meets: names, versions, help, sizes and cameras.
#include "support/test_support.hpp"

#include <gtest/gtest.h>

using namespace macchia;
namespace fs = std::filesystem;

TEST(Cli, anUnknownCommandIsNamedWithTheClosestOne) {
  const auto r = test::runMacchia({"rendr", "x"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("unknown command 'rendr'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'render'?"), std::string::npos) << r.err;
  const auto far = test::runMacchia({"flurble"});
  EXPECT_EQ(far.exitCode, 2);
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
  EXPECT_NE(far.err.find("commands: "), std::string::npos) << far.err;
}

TEST(Cli, versionAnswersAfterAnySubcommand) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--version"},
                                               {"render", "--version"},
                                               {"build", "--version"},
                                               {"walk", "a", "b", "--version"}}) {
    const auto r = test::runMacchia(args);
    EXPECT_EQ(r.exitCode, 0) << args.front() << ": " << r.err;
    EXPECT_EQ(r.out.rfind("macchia ", 0), 0u) << r.out;
  }
}

// Issue 22: `macchia` is a launcher: the version loads no library of the
// program's (GDAL, OpenCV, GL: hundreds), a command runs the program beside it
// (or its own small one).
TEST(Cli, theVersionLoadsNoneOfTheProgramsLibraries) {
  auto inits = [](const std::string& err) {
    std::size_t n = 0;
    for (std::size_t at = err.find("calling init:"); at != std::string::npos;
         at = err.find("calling init:", at + 1))
      ++n;
    return n;
  };
  const auto v = test::runMacchiaUnder("LD_DEBUG=libs ", {"--version"});
  EXPECT_EQ(v.exitCode, 0);
  EXPECT_EQ(v.out.rfind("macchia ", 0), 0u) << v.out;
  EXPECT_LT(inits(v.err), 8u) << v.err.substr(0, 2000);
  EXPECT_EQ(v.err.find("libgdal"), std::string::npos);
  const auto h = test::runMacchiaUnder("LD_DEBUG=libs ", {"info", "--help"});
  EXPECT_EQ(h.exitCode, 0);
  EXPECT_NE(h.err.find("libgdal"), std::string::npos);
  EXPECT_GT(inits(h.err), 50u);
  // Usage and messages still name `macchia`.
  EXPECT_NE(h.out.find("macchia info"), std::string::npos) << h.out.substr(0, 300);
  // `mesh` runs in its own small program: a few libraries, no GDAL.
  const auto m = test::runMacchiaUnder("LD_DEBUG=libs ", {"mesh", "--help"});
  EXPECT_EQ(m.exitCode, 0);
  EXPECT_EQ(m.err.find("libgdal"), std::string::npos);
  EXPECT_LT(inits(m.err), 20u) << m.err.substr(0, 2000);
  EXPECT_NE(m.out.find("macchia mesh"), std::string::npos) << m.out.substr(0, 300);
}

TEST(Cli, helpShowsTheDefaults) {
  const auto r = test::runMacchia({"render", "--help"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("1280x720"), std::string::npos) << r.out;     // --size
  EXPECT_NE(r.out.find("shot.png"), std::string::npos) << r.out;     // -o
  EXPECT_NE(r.out.find("(default 60)"), std::string::npos) << r.out; // --fov
  const auto b = test::runMacchia({"mesh", "--help"});
  EXPECT_NE(b.out.find("--error"), std::string::npos);
}

TEST(Cli, everySizeOptionTakesTheSameWxH) {
  const std::string bundle = test::sampleBundle().string();
  for (const char* cmd : {"render", "view"}) {
    for (const char* bad : {"x12", "1e3x10", "99999999999x1"}) {
      const auto r = test::runMacchia({cmd, bundle, "--size", bad});
      EXPECT_EQ(r.exitCode, 2) << cmd << " " << bad;
      EXPECT_NE(r.err.find(std::string(cmd) + " --size: expected WxH with 8..16384"),
                std::string::npos)
          << cmd << " " << bad << ": " << r.err;
    }
  }
}

TEST(Cli, renderWithoutOutputSaysWhereItWrote) {
  const fs::path dir = test::freshDir("cli_render");
  const std::string cmd = "cd '" + dir.string() + "' && '" + test::macchiaExe().string() +
                          "' render '" + test::sampleBundle().string() +
                          "' --size 64x36 --agl 300 --pitch -30 > out.txt 2> err.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::readFile(dir / "err.txt");
  EXPECT_TRUE(fs::exists(dir / "shot.png"));
  EXPECT_NE(test::readFile(dir / "out.txt").find("wrote shot.png (64x36)"), std::string::npos);
}

TEST(Cli, cameraNumbersAreCheckedWithTheCommandsName) {
  const std::string bundle = test::sampleBundle().string();
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  for (const Case& c : std::vector<Case>{
           {{"render", bundle, "--heading", "inf"}, "render --heading: expected degrees"},
           {{"render", bundle, "--lat", "nan", "--lon", "35"}, "render --lat: expected"},
           {{"render", bundle, "--fov", "nan"}, "render --fov: expected"},
           {{"render", bundle, "--sun-elevation", "nan"}, "render --sun-elevation: expected"},
           {{"render", bundle, "--alt", "300", "--agl", "3"}, "give --alt or --agl, not both"},
           {{"view", bundle, "--pitch", "100"}, "view --pitch: expected degrees in -90..90"},
           {{"render", bundle, "-o", test::freshDir("cli_dir").string()}, "is a folder"}}) {
    const auto r = test::runMacchia(c.args);
    EXPECT_EQ(r.exitCode, 2) << c.expected << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
}

// Issue 39: an empty output path is bad input (exit 2, naming -o) for every
// command that takes one, never an internal error; `mesh --tile 0` is
// documented as "choose for me".
TEST(Cli, anEmptyOutputPathIsBadInputForEveryCommand) {
  const std::string scene = test::sampleScene().string(), bundle = test::sampleBundle().string();
  const std::vector<std::vector<std::string>> commands = {
      {"build", scene, "-o", ""},         {"build", scene, "--output="},
      {"classify", scene, "-o", ""},      {"compare", bundle, "--output", ""},
      {"export-tiles", bundle, "-o", ""}, {"mesh", scene, "-o", ""},
      {"render", bundle, "-o", ""},       {"test-island", "-o", ""},
      {"walk", bundle, "-o", ""}};
  for (const auto& args : commands) {
    const auto r = test::runMacchia(args);
    EXPECT_EQ(r.exitCode, 2) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("-o: an empty path"), std::string::npos) << args[0] << ": " << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  }
  const auto help = test::runMacchia({"mesh", "--help"});
  EXPECT_NE(help.out.find("0 (the default) chooses"), std::string::npos) << help.out;
}
