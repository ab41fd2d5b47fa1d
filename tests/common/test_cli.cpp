// lfc::cli over CLI11: what the programs' error messages are built from. An option short of
// its value is named, whatever its place; unknown arguments are kept in order; the last of a
// repeated option wins; a value that looks like an option or a negative number is a value;
// -h / --help is help, not an error; --version prints the version, not an error.
#include "lfc/common/cli.hpp"

#include <gtest/gtest.h>

namespace lfc::cli {
namespace {

struct Line {
  CLI::App app{"test", "prog"};
  std::string config;
  std::vector<std::string> words;
  Line() {
    configure(app);
    app.add_option("--config", config);
    app.add_option("--pose")->type_size(3);
    app.add_flag("--load");
    app.add_option("words", words);
  }
};

TEST(Cli, AnOptionWithoutItsValueIsNamed) {
  Line l;
  const Parsed p = parse(l.app, {"--load", "--config"});
  ASSERT_TRUE(p.error.has_value());
  EXPECT_EQ(p.error->kind, ArgError::Kind::kMissingValue);
  EXPECT_EQ(p.error->argument, "--config");
  Line m;
  const Parsed q = parse(m.app, {"--pose", "1", "2"});
  ASSERT_TRUE(q.error.has_value());
  EXPECT_EQ(q.error->argument, "--pose");
}

TEST(Cli, UnknownArgumentsAreKeptInOrder) {
  Line l;
  const Parsed p = parse(l.app, {"a", "--fly", "--config", "x.yaml", "-q", "b"});
  EXPECT_FALSE(p.error.has_value());
  EXPECT_FALSE(p.help);
  EXPECT_EQ(l.config, "x.yaml");
  EXPECT_EQ(unknown(l.app), (std::vector<std::string>{"--fly", "-q"}));
  EXPECT_EQ(l.words, (std::vector<std::string>{"a", "b"}));
}

TEST(Cli, LastValueWinsAndValuesMayLookLikeOptions) {
  Line l;
  EXPECT_FALSE(parse(l.app, {"--config", "a", "--config", "--b", "--pose", "1.5", "-2", "-0.75"}).error.has_value());
  EXPECT_EQ(l.config, "--b");
  EXPECT_EQ(values(l.app, "--pose", 3), (std::vector<std::string>{"1.5", "-2", "-0.75"}));
  EXPECT_FALSE(values(l.app, "--load", 0).has_value()) << "not given";
  EXPECT_TRUE(unknown(l.app).empty());
}

TEST(Cli, HelpIsNotAnError) {
  Line l;
  const Parsed p = parse(l.app, {"--config", "a", "-h"});
  EXPECT_TRUE(p.help);
  EXPECT_FALSE(p.error.has_value());
  Line m;
  EXPECT_TRUE(parse(m.app, {"--help"}).help);
}

TEST(Cli, VersionPrintsTheProgramAndLfcsVersionAndIsNotAnError) {
  Line l;
  ::testing::internal::CaptureStdout();
  const Parsed p = parse(l.app, {"--version"});
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_TRUE(p.version);
  EXPECT_FALSE(p.help);
  EXPECT_FALSE(p.error.has_value());
  EXPECT_EQ(out, std::string("prog ") + version() + "\n");
  EXPECT_STRNE(version(), "");
  Line m;
  EXPECT_FALSE(parse(m.app, {"--config", "a"}).version);
}

}  // namespace
}  // namespace lfc::cli
