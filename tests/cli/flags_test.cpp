// The one flag parser of every subcommand (cli/flags.hpp).
#include "cli/flags.hpp"

#include <gtest/gtest.h>

#include "engine/errors.hpp"

using namespace adit;

namespace {
std::string error(const std::vector<std::string>& args) {
  try {
    const Flags f(args, {"--seed", "--set", "--jobs", "--timeout"}, {"--quiet"});
    (void)f.seed();
    (void)f.count("--jobs", 1, 1, 4096);
    (void)f.seconds("--timeout", 1);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Flags, ValuesSwitchesAndPositionalsAreTyped) {
  const Flags f({"a.lua", "--seed", "42", "--quiet", "--set", "x=1", "b.lua", "--set", "y=two", "--timeout", "2.5"},
                {"--seed", "--set", "--timeout"}, {"--quiet", "--plot"});
  EXPECT_EQ(f.positional(), (std::vector<std::string>{"a.lua", "b.lua"}));
  EXPECT_EQ(f.seed(), 42u);
  EXPECT_TRUE(f.has("--quiet"));
  EXPECT_FALSE(f.has("--plot"));
  EXPECT_EQ(f.sets(), (Overrides{{"x", "1"}, {"y", "two"}}));
  EXPECT_EQ(f.seconds("--timeout", 9), 2.5);
  EXPECT_EQ(f.count("--jobs", 3, 1, 8), 3u);  // not given: the fallback
}

TEST(Flags, EverySubcommandTakesTheSameSeeds) {
  EXPECT_EQ(Flags({"--seed", "18446744073709551615"}, {"--seed"}, {}).seed(), UINT64_MAX);
  EXPECT_EQ(error({"--seed", "18446744073709551616"}),
            "--seed 18446744073709551616: expected a whole number up to 18446744073709551615");
  EXPECT_EQ(error({"--seed", "-1"}), "--seed -1: expected a whole number up to 18446744073709551615");
  EXPECT_EQ(error({"--seed", "1e3"}), "--seed 1e3: expected a whole number up to 18446744073709551615");
}

TEST(Flags, BadFlagsAreNamed) {
  EXPECT_EQ(error({"--sed", "3"}), "unknown option --sed (did you mean '--seed'?)");
  EXPECT_EQ(error({"--seed"}), "--seed: missing value");
  EXPECT_EQ(error({"--set", "=3"}), "--set =3: expected key=value");
  EXPECT_EQ(error({"--jobs", "0"}), "--jobs 0: expected a whole number >= 1");
  EXPECT_EQ(error({"--jobs", "5000"}), "--jobs 5000: expected a whole number up to 4096");
  EXPECT_EQ(error({"--timeout", "nan"}), "--timeout nan: expected seconds > 0");
  EXPECT_EQ(error({"--timeout", "-1"}), "--timeout -1: expected seconds > 0");
}
