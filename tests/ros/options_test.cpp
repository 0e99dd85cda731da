// adit-ros's settings from its environment: the defaults, each time mode, and a bad value
// named with what is expected.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "options.hpp"

using namespace adit::ros_bridge;

namespace {

BridgeOptions read(const std::map<std::string, std::string>& vars) {
  return readOptions([&vars](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  });
}

std::string error(const std::map<std::string, std::string>& vars) {
  try {
    read(vars);
  } catch (const BadOption& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(BridgeOptions, DefaultsToRealTime) {
  const BridgeOptions o = read({});
  EXPECT_EQ(o.time, TimeMode::RealTime);
  EXPECT_EQ(o.rtf, 1.0);
  EXPECT_FALSE(o.points);
  EXPECT_EQ(describe(o), "real time x1");
  EXPECT_EQ(read({{"ADIT_ROS_TIME", ""}}).time, TimeMode::RealTime);  // empty is unset
}

TEST(BridgeOptions, EachTimeMode) {
  EXPECT_EQ(describe(read({{"ADIT_ROS_RTF", "4"}})), "real time x4");
  EXPECT_EQ(describe(read({{"ADIT_ROS_TIME", "fast"}})), "as fast as possible");
  const BridgeOptions l = read({{"ADIT_ROS_TIME", "lockstep"}, {"ADIT_ROS_SETPOINT_HZ", "50"}, {"ADIT_ROS_RTF", "2"}});
  EXPECT_EQ(l.time, TimeMode::Lockstep);
  EXPECT_EQ(describe(l), "lockstep 50 Hz, else real time x2");
  EXPECT_TRUE(read({{"ADIT_ROS_POINTS", "1"}}).points);
  // The longest fits the hello's 64 characters with adit-ros's "adit-ros (...)" around it.
  const BridgeOptions longest =
      read({{"ADIT_ROS_TIME", "lockstep"}, {"ADIT_ROS_SETPOINT_HZ", "999.999"}, {"ADIT_ROS_RTF", "0.001234"}});
  EXPECT_LE(describe(longest).size() + 11, 64u) << describe(longest);
}

TEST(BridgeOptions, ABadValueNamesTheVariableAndWhatIsExpected) {
  EXPECT_EQ(error({{"ADIT_ROS_TIME", "slow"}}), "ADIT_ROS_TIME='slow': expected realtime, fast or lockstep");
  EXPECT_EQ(error({{"ADIT_ROS_RTF", "0"}}), "ADIT_ROS_RTF='0': expected a number 0.001..1000");
  EXPECT_EQ(error({{"ADIT_ROS_RTF", "4x"}}), "ADIT_ROS_RTF='4x': expected a number 0.001..1000");
  EXPECT_EQ(error({{"ADIT_ROS_RTF", "nan"}}), "ADIT_ROS_RTF='nan': expected a number 0.001..1000");
  EXPECT_EQ(error({{"ADIT_ROS_TIME", "fast"}, {"ADIT_ROS_RTF", "2"}}),
            "ADIT_ROS_RTF is not for ADIT_ROS_TIME=fast (it has no factor)");
  EXPECT_EQ(error({{"ADIT_ROS_SETPOINT_HZ", "0.5"}}), "ADIT_ROS_SETPOINT_HZ='0.5': expected a number 1..1000");
  EXPECT_EQ(error({{"ADIT_ROS_POINTS", "yes"}}), "ADIT_ROS_POINTS='yes': expected 0 or 1");
}
