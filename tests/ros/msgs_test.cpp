// The mavros_msgs definitions adit carries (ros/mavros_msgs) are the real package's: a ROS
// node built against MAVROS 1.x's mavros_msgs (ROS Noetic) checks each topic's and service's
// MD5 sum when it connects, so each is pinned here to the real one. And a message goes
// through roscpp's serialization as ROS sends it.
#include <gtest/gtest.h>
#include <mavros_msgs/CommandBool.h>
#include <mavros_msgs/CommandTOL.h>
#include <mavros_msgs/ExtendedState.h>
#include <mavros_msgs/PositionTarget.h>
#include <mavros_msgs/SetMode.h>
#include <mavros_msgs/State.h>
#include <ros/serialization.h>

#include <string>
#include <vector>

namespace {

template <class M>
std::string md5() {
  return ros::message_traits::MD5Sum<M>::value();
}
template <class S>
std::string serviceMd5() {
  return ros::service_traits::MD5Sum<S>::value();
}

}  // namespace

// The sums of mavros_msgs 1.x as its generated code states them.
TEST(MavrosMsgs, EveryDefinitionHasTheRealPackagesMd5) {
  EXPECT_EQ(md5<mavros_msgs::State>(), "65cd0a9fff993b062b91e354554ec7e9");
  EXPECT_EQ(md5<mavros_msgs::ExtendedState>(), "ae780b1800fe17b917369d21b90058bd");
  EXPECT_EQ(md5<mavros_msgs::PositionTarget>(), "dedb0081aaf8cb20209737746bb49117");
  EXPECT_EQ(serviceMd5<mavros_msgs::CommandBool>(), "e09abbb4e5bae6b558e5010966eb6e9e");
  EXPECT_EQ(serviceMd5<mavros_msgs::SetMode>(), "e4f18fa93379f9ff1780d270ce110203");
  EXPECT_EQ(serviceMd5<mavros_msgs::CommandTOL>(), "93ff4eaa9907f58c0e7a909cddce23e2");
  EXPECT_STREQ(ros::message_traits::DataType<mavros_msgs::State>::value(), "mavros_msgs/State");
  EXPECT_STREQ(ros::service_traits::DataType<mavros_msgs::SetMode>::value(), "mavros_msgs/SetMode");
}

TEST(MavrosMsgs, APositionTargetSurvivesRoscppSerialization) {
  mavros_msgs::PositionTarget p;
  p.header.stamp = ros::Time(12, 345000000);
  p.header.frame_id = "map";
  p.coordinate_frame = mavros_msgs::PositionTarget::FRAME_LOCAL_NED;
  p.type_mask = mavros_msgs::PositionTarget::IGNORE_AFX | mavros_msgs::PositionTarget::IGNORE_AFY |
                mavros_msgs::PositionTarget::IGNORE_AFZ | mavros_msgs::PositionTarget::IGNORE_YAW_RATE;
  p.position.x = 1.5;
  p.velocity.z = -0.25;
  p.yaw = 0.75f;
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(p));
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, p);
  mavros_msgs::PositionTarget q;
  ros::serialization::IStream in(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::deserialize(in, q);
  EXPECT_EQ(q.header.stamp, p.header.stamp);
  EXPECT_EQ(q.header.frame_id, "map");
  EXPECT_EQ(q.type_mask, 0x9c0);
  EXPECT_EQ(q.position.x, 1.5);
  EXPECT_EQ(q.velocity.z, -0.25);
  EXPECT_EQ(q.yaw, 0.75f);
  EXPECT_EQ(std::string(mavros_msgs::State::MODE_PX4_OFFBOARD), "OFFBOARD");
  EXPECT_EQ(mavros_msgs::ExtendedState::LANDED_STATE_ON_GROUND, 1);
}
