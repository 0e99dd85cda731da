#include "scripting/table_reader.hpp"

#include <gtest/gtest.h>

#include "scripting/lua_state.hpp"

using namespace adit;

namespace {
struct Fixture : ::testing::Test {
  LuaPtr L = newSandboxedState();
  void push(const char* lua) {
    ASSERT_EQ(luaL_dostring(L.get(), (std::string("return ") + lua).c_str()), LUA_OK) << lua_tostring(L.get(), -1);
  }
  std::string errorOf(const std::function<void(TableReader&)>& f) {
    try {
      TableReader t(L.get(), -1, "person[2]");
      f(t);
      t.finish();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};
}  // namespace

TEST(LuaBudget, TimeBudgetStopsASlowScript) {
  LuaBudget b;
  b.max_cpu_s = 0.05;
  LuaPtr L = newSandboxedState(b);
  ASSERT_EQ(luaL_loadstring(L.get(), "local x = 0\nwhile true do x = x + 1 end"), LUA_OK);
  ASSERT_NE(lua_pcall(L.get(), 0, 0, 0), LUA_OK);
  const std::string msg = lua_tostring(L.get(), -1);
  EXPECT_NE(msg.find("time budget exceeded"), std::string::npos) << msg;
  EXPECT_NE(msg.find(":2:"), std::string::npos) << msg;
}

TEST(DidYouMean, SuggestsTheClosestKnownWord) {
  EXPECT_EQ(didYouMean("sped", {"speed", "path", "loop"}), " (did you mean 'speed'?)");
  EXPECT_EQ(didYouMean("xyzzy", {"speed", "path"}), "");
}

using TableReaderTest = Fixture;

TEST_F(TableReaderTest, ReadsValuesWithDefaults) {
  push("{ speed = 1.5, loop = true, name = 'bob', at = {1, 2} }");
  TableReader t(L.get(), -1, "person[1]");
  EXPECT_EQ(t.number("speed", 1.0), 1.5);
  EXPECT_EQ(t.number("radius", 0.25), 0.25);
  EXPECT_TRUE(t.boolean("loop", false));
  EXPECT_EQ(t.string("name", ""), "bob");
  EXPECT_EQ(t.vec3("at", true), Eigen::Vector3d(1, 2, 0));
  EXPECT_NO_THROW(t.finish());
}

TEST_F(TableReaderTest, WrongTypeNamesTheKeyPathAndTheValue) {
  push("{ speed = 'fast' }");
  EXPECT_EQ(errorOf([](TableReader& t) { t.number("speed", 1.0); }),
            "person[2].speed: expected a number or a distribution, got \"fast\"");
}

TEST_F(TableReaderTest, UnknownKeySuggestsTheKnownOne) {
  push("{ sped = 1.0 }");
  EXPECT_EQ(errorOf([](TableReader& t) { t.number("speed", 1.0); }),
            "person[2]: unknown key 'sped' (did you mean 'speed'?)");
}

TEST_F(TableReaderTest, NanAndShortVectorsAreRefused) {
  push("{ speed = 0/0, at = {1} }");
  EXPECT_NE(errorOf([](TableReader& t) { t.number("speed", 1.0); }).find("finite"), std::string::npos);
  push("{ at = {1} }");
  EXPECT_NE(errorOf([](TableReader& t) { t.vec3("at"); }).find("person[2].at: expected a vector {x, y, z}"),
            std::string::npos);
}
