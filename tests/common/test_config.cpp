#include <gtest/gtest.h>

#include "lfc/common/config.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>

using lfc::config::ConfigError;
using lfc::config::Range;
using lfc::config::Section;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Config, ReadsNumbersListsAndNestedSections) {
  const auto s = Section::load_string("a_m: 1.5\npos_m: [0, 1, 2]\nsub: {k: true, name: x}\n", "t.yaml");
  EXPECT_DOUBLE_EQ(s.number("a_m"), 1.5);
  EXPECT_EQ((s.numbers<3>("pos_m")), (std::array<double, 3>{0, 1, 2}));
  const auto sub = s.section("sub");
  EXPECT_TRUE(sub.boolean("k"));
  EXPECT_EQ(sub.text("name"), "x");
  EXPECT_NO_THROW(sub.finish());
  EXPECT_NO_THROW(s.finish());
}

TEST(Config, OutOfRangeNamesFileLineKeyAndRange) {
  const auto s = Section::load_string("pos:\n  max_tilt_deg: 95\n", "config/lfcd.yaml");
  const auto pos = s.section("pos");
  EXPECT_EQ(error_of([&] { (void)pos.number("max_tilt_deg", Range{0, 60}); }),
            "config/lfcd.yaml:2: pos.max_tilt_deg: 95 is out of range [0, 60]");
}

TEST(Config, MissingKeyIsNamed) {
  const auto s = Section::load_string("a: 1\n", "f.yaml");
  EXPECT_EQ(error_of([&] { (void)s.number("rate_hz"); }), "f.yaml:1: rate_hz: required key is missing");
}

TEST(Config, UnknownKeyIsRejectedByFinish) {
  const auto s = Section::load_string("rate_hz: 100\nrate_hx: 3\n", "f.yaml");
  (void)s.number("rate_hz");
  EXPECT_EQ(error_of([&] { s.finish(); }), "f.yaml:2: rate_hx: unknown key");
}

TEST(Config, WrongTypesAreNamed) {
  const auto s = Section::load_string("n: abc\nl: [1, x]\nb: maybe\nc: fast\ni: 1.5\nnan: .nan\n", "f.yaml");
  EXPECT_EQ(error_of([&] { (void)s.number("n"); }), "f.yaml:1: n: expected a number, got 'abc'");
  EXPECT_EQ(error_of([&] { (void)s.number_list("l"); }), "f.yaml:2: l[1]: expected a number, got 'x'");
  EXPECT_EQ(error_of([&] { (void)s.boolean("b"); }), "f.yaml:3: b: expected true or false, got 'maybe'");
  EXPECT_EQ(error_of([&] { (void)s.choice("c", {"slow", "medium"}); }),
            "f.yaml:4: c: 'fast' is not one of: slow, medium");
  EXPECT_EQ(error_of([&] { (void)s.integer("i"); }), "f.yaml:5: i: '1.5' is not an integer");
  EXPECT_EQ(error_of([&] { (void)s.number("nan"); }), "f.yaml:6: nan: '.nan' is not a finite number");
}

TEST(Config, ListLengthIsChecked) {
  const auto s = Section::load_string("p: [1, 2]\n", "f.yaml");
  EXPECT_EQ(error_of([&] { (void)s.numbers<3>("p"); }), "f.yaml:1: p: expected 3 numbers, got 2");
}

TEST(Config, SyntaxErrorAndMissingFileNameTheFile) {
  EXPECT_EQ(error_of([] { (void)Section::load_string("a: [1, 2\n", "bad.yaml"); }).rfind("bad.yaml:", 0), 0u);
  EXPECT_EQ(error_of([] { (void)Section::load_file("/nonexistent/x.yaml"); }),
            "/nonexistent/x.yaml: file not found");
}

TEST(Config, FallbacksApplyOnlyWhenAbsent) {
  const auto s = Section::load_string("a: 2\n", "f.yaml");
  EXPECT_DOUBLE_EQ(s.number("a", 7.0, Range{0, 10}), 2.0);
  EXPECT_DOUBLE_EQ(s.number("b", 7.0, Range{0, 10}), 7.0);
  EXPECT_NO_THROW(s.finish());
}

TEST(Config, ListOfSectionsIsIndexedInErrors) {
  const auto s = Section::load_string("obstacles:\n  - {radius_m: 0.3}\n  - {radius_m: -1}\n", "s.yaml");
  const auto obs = s.sections("obstacles");
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_EQ(error_of([&] { (void)obs[1].number("radius_m", Range{0, 10}); }),
            "s.yaml:3: obstacles[1].radius_m: -1 is out of range [0, 10]");
}

}  // namespace

// ---- named files and the data folder

namespace named {

namespace fs = std::filesystem;

struct Tree {
  fs::path root = fs::temp_directory_path() / ("lfc_named_" + std::to_string(::getpid()));
  Tree() { fs::remove_all(root); }
  ~Tree() { fs::remove_all(root); }
  fs::path touch(const fs::path& rel) const {
    const fs::path p = root / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << "x: 1\n";
    return p;
  }
};

// Sets LFC_DATA_DIR for one test and restores what was there.
struct DataDir {
  std::optional<std::string> before;
  explicit DataDir(const fs::path& p) {
    if (const char* v = std::getenv("LFC_DATA_DIR")) before = v;
    ::setenv("LFC_DATA_DIR", p.c_str(), 1);
  }
  ~DataDir() {
    if (before) {
      ::setenv("LFC_DATA_DIR", before->c_str(), 1);
    } else {
      ::unsetenv("LFC_DATA_DIR");
    }
  }
};

TEST(NamedFile, ANameIsLookedUpBesideTheFileThenInItsParentThenInTheDataFolder) {
  Tree t;
  const DataDir data(t.root / "share");
  const fs::path referring = t.touch("etc/lfc/lfcd.yaml");
  const fs::path installed = t.touch("share/vehicles/quad.yaml");
  using lfc::config::resolve_named_file;
  EXPECT_EQ(resolve_named_file("quad", "vehicles", referring.string(), "vehicle"), installed.string());
  const fs::path parent = t.touch("etc/vehicles/quad.yaml");
  EXPECT_EQ(resolve_named_file("quad", "vehicles", referring.string(), "vehicle"), parent.string());
  const fs::path beside = t.touch("etc/lfc/vehicles/quad.yaml");
  EXPECT_EQ(resolve_named_file("quad", "vehicles", referring.string(), "vehicle"), beside.string());
  // No referring file (a program's own default): the data folder only.
  EXPECT_EQ(resolve_named_file("quad", "vehicles", "", "vehicle"), installed.string());
}

TEST(NamedFile, APathIsTakenAsGivenOrRelativeToTheReferringFile) {
  Tree t;
  const fs::path referring = t.touch("cfg/lfcd.yaml");
  const fs::path mine = t.touch("cfg/mine/v.yaml");
  EXPECT_EQ(lfc::config::resolve_named_file("mine/v.yaml", "vehicles", referring.string(), "vehicle"), mine.string());
  EXPECT_EQ(lfc::config::resolve_named_file(mine.string(), "vehicles", referring.string(), "vehicle"), mine.string());
  const std::string e = error_of(
      [&] { (void)lfc::config::resolve_named_file("nope/v.yaml", "vehicles", referring.string(), "vehicle"); });
  EXPECT_NE(e.find(referring.string() + ": vehicle: file 'nope/v.yaml' not found"), std::string::npos) << e;
}

TEST(NamedFile, AnUnknownNameNamesTheKeyAndEveryPlaceTried) {
  Tree t;
  const DataDir data(t.root / "share");
  const fs::path referring = t.touch("etc/lfc/lfcd.yaml");
  const std::string e =
      error_of([&] { (void)lfc::config::resolve_named_file("ghost", "gains", referring.string(), "gains"); });
  EXPECT_NE(e.find(referring.string() + ": gains: 'ghost' is neither a file nor a name in gains"), std::string::npos) << e;
  for (const fs::path& p : {t.root / "etc/lfc/gains/ghost.yaml", t.root / "etc/gains/ghost.yaml",
                            t.root / "share/gains/ghost.yaml"}) {
    EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  }
}

TEST(DataDir, IsShareLfcBesideTheProgramsBinUnlessLfcDataDirIsSet) {
  namespace fs = std::filesystem;
  {
    const DataDir data("/somewhere/else");
    EXPECT_EQ(lfc::config::data_dir(), "/somewhere/else");
  }
  std::optional<std::string> before;
  if (const char* v = std::getenv("LFC_DATA_DIR")) before = v;
  ::unsetenv("LFC_DATA_DIR");
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  EXPECT_EQ(lfc::config::data_dir(), (exe.parent_path().parent_path() / "share" / "lfc").string());
  // This test runs from build/<preset>/bin: the build tree's share/lfc holds the data.
  EXPECT_TRUE(fs::exists(fs::path(lfc::config::data_dir()) / "gains" / "default.yaml"));
  if (before) ::setenv("LFC_DATA_DIR", before->c_str(), 1);
}

}  // namespace named
