#include "common/util/flags.h"

#include <gtest/gtest.h>

namespace cfsnav {
namespace {

struct Parsed {
  std::string name;
  int64_t count = 7;
  double rate = 0.5;
  std::optional<int64_t> limit;
  std::optional<double> seconds;
  bool verbose = false;
  std::vector<std::string> sets;
  std::vector<std::string> positional;
  std::vector<int64_t> counts{1, 2};
  std::vector<double> distances{1.5};
};

FlagParser MakeParser(Parsed* p, bool positional) {
  FlagParser parser("prog", "test program");
  parser.AddString("name", &p->name, "a name");
  parser.AddInt("count", &p->count, {-5, 100}, "a count");
  parser.AddDouble("rate", &p->rate, {0, 10}, "a rate");
  parser.AddInt("limit", &p->limit, {1, 256}, "a limit (default: the config's)");
  parser.AddDouble("seconds", &p->seconds, {0.5, 60}, "a time (default: none)");
  parser.AddBool("verbose", &p->verbose, "talk");
  parser.AddRepeated("set", &p->sets, "override");
  parser.AddIntList("counts", &p->counts, {1, 16}, "counts");
  parser.AddDoubleList("distances", &p->distances, {0.1, 100}, "distances");
  if (positional) parser.AllowPositional(&p->positional, "FILE");
  return parser;
}

TEST(FlagParserTest, ParsesBothValueForms) {
  Parsed p;
  auto parser = MakeParser(&p, false);
  ASSERT_TRUE(parser.Parse({"--name", "abc", "--count=12", "--rate", "2.5", "--verbose"}).ok());
  EXPECT_EQ(p.name, "abc");
  EXPECT_EQ(p.count, 12);
  EXPECT_DOUBLE_EQ(p.rate, 2.5);
  EXPECT_TRUE(p.verbose);
}

TEST(FlagParserTest, KeepsDefaultsOfFlagsNotGiven) {
  Parsed p;
  auto parser = MakeParser(&p, false);
  ASSERT_TRUE(parser.Parse(std::vector<std::string>{}).ok());
  EXPECT_EQ(p.count, 7);
  EXPECT_FALSE(p.verbose);
}

TEST(FlagParserTest, CollectsRepeatedFlagsInOrder) {
  Parsed p;
  auto parser = MakeParser(&p, false);
  ASSERT_TRUE(parser.Parse({"--set", "a=1", "--set=b=2"}).ok());
  EXPECT_EQ(p.sets, (std::vector<std::string>{"a=1", "b=2"}));
}

TEST(FlagParserTest, RejectsUnknownFlagsNamingThem) {
  Parsed p;
  auto parser = MakeParser(&p, false);
  const Status s = parser.Parse({"--nmae", "x"});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "unknown flag --nmae (see --help)");
}

TEST(FlagParserTest, RejectsBadNumbersNamingFlagAndValue) {
  Parsed p;
  auto parser = MakeParser(&p, false);
  EXPECT_EQ(parser.Parse({"--count", "12x"}).message(), "--count = \"12x\": expected an integer");
  Parsed q;
  auto parser2 = MakeParser(&q, false);
  EXPECT_EQ(parser2.Parse({"--rate=nan"}).message(), "--rate = \"nan\": expected a finite number");
}

// Every number has its range; -3 is not a count of actors, and not a way to ask for the default.
TEST(FlagParserTest, RejectsNumbersOutsideTheirRangeNamingTheRange) {
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--count", "101"}, "--count = \"101\": must be in [-5, 100]"},
           {{"--count=-6"}, "--count = \"-6\": must be in [-5, 100]"},
           {{"--limit", "-3"}, "--limit = \"-3\": must be in [1, 256]"},
           {{"--limit", "0"}, "--limit = \"0\": must be in [1, 256]"},
           {{"--rate", "10.5"}, "--rate = \"10.5\": must be in [0, 10]"},
           {{"--seconds", "0.25"}, "--seconds = \"0.25\": must be in [0.5, 60]"}}) {
    Parsed p;
    auto parser = MakeParser(&p, false);
    EXPECT_EQ(parser.Parse(args).message(), message);
  }
}

TEST(FlagParserTest, AnOptionalFlagIsEmptyUnlessGiven) {
  Parsed p;
  auto parser = MakeParser(&p, false);
  ASSERT_TRUE(parser.Parse(std::vector<std::string>{}).ok());
  EXPECT_FALSE(p.limit.has_value());
  EXPECT_FALSE(p.seconds.has_value());
  Parsed q;
  auto given = MakeParser(&q, false);
  ASSERT_TRUE(given.Parse({"--limit", "1", "--seconds=0.5", "--count", "-5"}).ok());
  EXPECT_EQ(q.limit, 1);
  EXPECT_EQ(q.seconds, 0.5);
  EXPECT_EQ(q.count, -5);
}

TEST(FlagParserTest, RejectsAMissingValueAndRepeatsOfSingleFlags) {
  Parsed p;
  auto parser = MakeParser(&p, false);
  EXPECT_EQ(parser.Parse({"--name"}).message(), "--name: missing value");
  Parsed q;
  auto parser2 = MakeParser(&q, false);
  EXPECT_EQ(parser2.Parse({"--count=1", "--count=2"}).message(), "--count given more than once");
}

TEST(FlagParserTest, ListsReplaceTheDefaultItemByItem) {
  Parsed p;
  auto defaults = MakeParser(&p, false);
  ASSERT_TRUE(defaults.Parse({}).ok());
  EXPECT_EQ(p.counts, (std::vector<int64_t>{1, 2}));
  Parsed q;
  auto given = MakeParser(&q, false);
  ASSERT_TRUE(given.Parse({"--counts", "4", "--distances=2,0.5,12"}).ok());
  EXPECT_EQ(q.counts, (std::vector<int64_t>{4}));
  EXPECT_EQ(q.distances, (std::vector<double>{2, 0.5, 12}));
}

TEST(FlagParserTest, AListNamesTheItemThatIsWrongAndKeepsTheDefault) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--counts=1,17", "--counts = \"1,17\": item 2 (\"17\") must be in [1, 16]"},
      {"--counts=1,,2", "--counts = \"1,,2\": item 2 (\"\") expected an integer"},
      {"--counts=", "--counts = \"\": item 1 (\"\") expected an integer"},
      {"--counts=3,", "--counts = \"3,\": item 2 (\"\") expected an integer"},
      {"--distances=2,x", "--distances = \"2,x\": item 2 (\"x\") expected a finite number"},
      {"--distances=0.05", "--distances = \"0.05\": item 1 (\"0.05\") must be in [0.1, 100]"},
      {"--distances=nan", "--distances = \"nan\": item 1 (\"nan\") expected a finite number"},
  };
  for (const auto& [arg, message] : cases) {
    Parsed p;
    auto parser = MakeParser(&p, false);
    EXPECT_EQ(parser.Parse({arg}).message(), message);
    EXPECT_EQ(p.counts, (std::vector<int64_t>{1, 2})) << arg;
    EXPECT_EQ(p.distances, (std::vector<double>{1.5})) << arg;
  }
}

TEST(FlagParserTest, PositionalArgumentsOnlyWhenAllowed) {
  Parsed p;
  auto strict = MakeParser(&p, false);
  EXPECT_FALSE(strict.Parse({"file.txt"}).ok());
  Parsed q;
  auto loose = MakeParser(&q, true);
  ASSERT_TRUE(loose.Parse({"check", "--count", "3", "file.txt"}).ok());
  EXPECT_EQ(q.positional, (std::vector<std::string>{"check", "file.txt"}));
}

TEST(FlagParserTest, HelpStopsParsingAndListsEveryFlag) {
  Parsed p;
  auto parser = MakeParser(&p, false);
  ASSERT_TRUE(parser.Parse({"--help", "--bogus"}).ok());
  EXPECT_TRUE(parser.help_requested());
  const std::string usage = parser.Usage();
  for (const char* f : {"--name", "--count", "--rate", "--verbose", "--set"}) {
    EXPECT_NE(usage.find(f), std::string::npos) << f;
  }
}

}  // namespace
}  // namespace cfsnav
