// The companion protocol: exact round trips, the checks on what a client sends, and a
// decoder that survives any bytes.
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <thread>
#include <chrono>

#include "autonomy/onboard_stack.hpp"
#include "protocol/codec.hpp"

using namespace adit;
namespace pb = adit::companion;

namespace {

template <class M>
M reparsed(const M& m) {
  M out;
  EXPECT_TRUE(out.ParseFromString(m.SerializeAsString()));
  return out;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

autonomy::CompanionInput sampleInput() {
  autonomy::CompanionInput in;
  in.t_us = 123456789;
  in.x.t_us = 123456000;
  in.x.p_WB = {1.0 / 3.0, -2.5e-300, 7.0};
  in.x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  in.status.armed = in.status.offboard = in.status.estimate_valid = true;
  in.status.battery_voltage_V = 15.9;
  in.imu.push_back({1000, {0.1, 0.2, 9.81}, {1e-3, -2e-3, 3e-3}});
  in.vio.push_back({2000, false, {1, 2, 3}, {0.1, 0, 0}, in.x.q_WB});
  in.compass.push_back({3000, 0.7});
  in.battery.push_back({4000, 15.2, 33.0});
  autonomy::StampedDepth d;
  d.image.t_us = 5000;
  d.image.seq = 42;
  d.image.width = 4;
  d.image.height = 2;
  d.image.fx = 228.5;
  d.image.depth_m = {1.0f, std::numeric_limits<float>::quiet_NaN(), 2.5f, 0.25f, 9.0f, 1e-7f, 3.0f, 4.0f};
  d.image.T_BC.translation() = Eigen::Vector3d(0.1, 0, 0);
  d.image.pixel_stride = 8;  // a grid frame (the other pixels NaN; here just a number to carry)
  d.x = in.x;
  d.pose_valid = true;
  in.depth.push_back(d);
  autonomy::StampedDetections s;
  s.sample.t_us = 6000;
  s.sample.detections.push_back({0.1, -0.05, 4.2, 1.7, 0.9});
  s.x = in.x;
  in.detections.push_back(s);
  return in;
}

}  // namespace

TEST(Protocol, AStepSurvivesTheWireBitForBit) {
  const autonomy::CompanionInput in = sampleInput();
  pb::ToClient m;
  protocol::encodeStep(in, m);
  autonomy::CompanionInput out;
  protocol::decodeStep(reparsed(m).step(), out);
  EXPECT_EQ(out.t_us, in.t_us);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(sameBits(out.x.p_WB[i], in.x.p_WB[i]));
  EXPECT_TRUE(sameBits(out.x.q_WB.w(), in.x.q_WB.w()));
  ASSERT_EQ(out.imu.size(), 1u);
  EXPECT_EQ(out.imu[0].accel_B, in.imu[0].accel_B);
  ASSERT_EQ(out.vio.size(), 1u);
  EXPECT_FALSE(out.vio[0].tracking);
  ASSERT_EQ(out.depth.size(), 1u);
  const auto& a = out.depth[0].image.depth_m;
  const auto& b = in.depth[0].image.depth_m;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);  // NaN pixels too
  EXPECT_EQ(out.depth[0].image.seq, 42u);
  EXPECT_EQ(out.depth[0].image.pixel_stride, 8);
  EXPECT_TRUE(out.depth[0].image.T_BC.isApprox(in.depth[0].image.T_BC, 0.0));
  ASSERT_EQ(out.detections.size(), 1u);
  EXPECT_EQ(out.detections[0].sample.detections[0].range_m, 4.2);
  EXPECT_TRUE(out.status.offboard);
}

TEST(Protocol, TheOnboardSettingsRoundTripThroughTheHello) {
  autonomy::OnboardDef d;
  d.planner.cruise_speed_mps = 0.4123456789;
  d.planner.collision_box_m = {0.8, 0.7, 0.35};
  d.mapping.every_nth_frame = 3;
  d.tracker.velocity_window_s = 2.5;
  autonomy::CompanionConfig c;
  c.parameters = autonomy::onboardParameters(d);
  pb::ToClient m;
  protocol::encodeHello(c, m);
  const autonomy::OnboardDef back = autonomy::onboardDefFrom(protocol::decodeHello(reparsed(m).hello()).parameters);
  EXPECT_EQ(autonomy::onboardParameters(back), autonomy::onboardParameters(d));
  EXPECT_THROW(autonomy::onboardDefFrom({{"planner.cruise_sped_mps", 1.0}}), InputError);
  EXPECT_THROW(autonomy::onboardDefFrom({{"mapping.every_nth_frame", 2.5}}), InputError);
  EXPECT_THROW(autonomy::onboardDefFrom({{"planner.cruise_speed_mps", -1.0}}), InputError);
}

// The client's depth grid reaches adit; a stride past 64 is refused with its field's name.
TEST(Protocol, TheClientsDepthGridRoundTripsAndIsChecked) {
  autonomy::ClientHello h;
  h.protocol_version = 1;
  h.rate_hz = 30;
  h.depth_every_nth = 6;
  h.depth_pixel_stride = 8;
  pb::ToAdit m;
  protocol::encodeClientHello(h, m);
  EXPECT_EQ(protocol::decodeClientHello(reparsed(m), 1000).depth_pixel_stride, 8);
  m.mutable_hello()->set_depth_pixel_stride(65);
  try {
    protocol::decodeClientHello(m, 1000);
    FAIL();
  } catch (const protocol::ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("hello.depth_pixel_stride: expected 0..64"), std::string::npos) << e.what();
  }
}

TEST(Protocol, AClientOfAnotherVersionIsRefusedWithBothVersions) {
  pb::ToAdit m;
  m.mutable_hello()->set_protocol_version(7);
  m.mutable_hello()->set_rate_hz(30);
  try {
    protocol::decodeClientHello(m, 1000);
    FAIL();
  } catch (const protocol::ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("version 7, adit speaks version 1"), std::string::npos) << e.what();
  }
  m.mutable_hello()->set_protocol_version(1);
  m.mutable_hello()->set_rate_hz(0);
  EXPECT_THROW(protocol::decodeClientHello(m, 1000), protocol::ProtocolError);
}

TEST(Protocol, AnActionIsCheckedFieldByField) {
  auto error = [](const pb::ToAdit& m) -> std::string {
    try {
      protocol::decodeAction(m);
    } catch (const protocol::ProtocolError& e) {
      return e.what();
    }
    return "";
  };
  pb::ToAdit m;
  m.mutable_action()->mutable_setpoint()->mutable_p_wb()->set_y(std::nan(""));
  EXPECT_EQ(error(m).rfind("action.setpoint.p_WB.y:", 0), 0u) << error(m);
  m.Clear();
  m.mutable_action()->mutable_setpoint()->set_form(pb::Setpoint::ATTITUDE);
  m.mutable_action()->mutable_setpoint()->mutable_q_wb()->set_w(2.0);
  EXPECT_NE(error(m).find("not a unit quaternion"), std::string::npos);
  m.mutable_action()->mutable_setpoint()->mutable_q_wb()->set_w(1.0);
  m.mutable_action()->mutable_setpoint()->set_thrust(1.5);
  EXPECT_NE(error(m).find("action.setpoint.thrust"), std::string::npos);
  m.mutable_action()->mutable_setpoint()->set_thrust(0.5);
  EXPECT_EQ(error(m), "");
  m.mutable_action()->set_command(static_cast<pb::Action::Command>(9));
  EXPECT_NE(error(m).find("action.command: unknown command 9"), std::string::npos);
  m.Clear();
  for (int i = 0; i < 17; ++i) m.mutable_action()->add_states_entered("S");
  EXPECT_NE(error(m).find("more than 16 states"), std::string::npos);
  m.Clear();
  m.mutable_action()->add_states_entered("bad\nname");
  EXPECT_NE(error(m).find("control character"), std::string::npos);
  m.Clear();
  pb::Value* v = m.mutable_action()->add_values();
  v->set_name("x");
  v->set_number(std::numeric_limits<double>::infinity());
  EXPECT_EQ(error(m).rfind("action.values[0].number", 0), 0u);
  m.Clear();
  m.mutable_hello();
  EXPECT_NE(error(m).find("expected an action"), std::string::npos);
}

// As the scenario loader is fuzzed: any bytes a client sends end in a ProtocolError or a
// checked action, never a crash or a hang. Random bytes and mutations of a valid action.
TEST(Protocol, AnyBytesFromAClientEndInAnErrorOrACheckedAction) {
  pb::ToAdit valid;
  protocol::encodeAction({}, valid);
  valid.mutable_action()->add_states_entered("Forward");
  const std::string good = valid.SerializeAsString();
  std::mt19937_64 rng(12345);
  int errors = 0, accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string bytes;
    if (i % 2 == 0) {
      bytes.resize(rng() % 64);
      for (char& c : bytes) c = static_cast<char>(rng());
    } else {
      bytes = good;
      for (int k = 0; k < 1 + static_cast<int>(rng() % 4); ++k) bytes[rng() % bytes.size()] = static_cast<char>(rng());
    }
    int sv[2];
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, sv), 0);
    std::string framed;
    std::size_t n = bytes.size();
    do {
      framed.push_back(static_cast<char>((n & 0x7f) | (n > 0x7f ? 0x80 : 0)));
      n >>= 7;
    } while (n);
    framed += bytes;
    if (i % 7 == 0) framed.resize(rng() % (framed.size() + 1));  // cut short, then closed
    ASSERT_EQ(::write(sv[1], framed.data(), framed.size()), static_cast<ssize_t>(framed.size()));
    ::close(sv[1]);
    protocol::Channel ch(sv[0]);
    pb::ToAdit m;
    try {
      ch.receive(m, 1000, protocol::kMaxClientMessageBytes);
      protocol::decodeAction(m);
      ++accepted;
    } catch (const protocol::ProtocolError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 1000);
  EXPECT_GT(accepted, 10);
}

TEST(Protocol, ASilentPeerTimesOutAndAnOversizedMessageIsNotRead) {
  int sv[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, sv), 0);
  protocol::Channel ch(sv[0]);
  pb::ToAdit m;
  try {
    ch.receive(m, 50, protocol::kMaxClientMessageBytes);
    FAIL();
  } catch (const protocol::ProtocolError& e) {
    EXPECT_STREQ(e.what(), "no answer within 0.05 s");
  }
  const unsigned char huge[] = {0x80, 0x80, 0x80, 0x80, 0x10};  // 2^32 bytes
  ASSERT_EQ(::write(sv[1], huge, sizeof huge), static_cast<ssize_t>(sizeof huge));
  try {
    ch.receive(m, 1000, protocol::kMaxClientMessageBytes);
    FAIL();
  } catch (const protocol::ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("4294967296 bytes"), std::string::npos) << e.what();
  }
  ::close(sv[1]);
}

// The lockstep poll (setSpin) changes when a read sleeps, nothing of what it reads or how it
// fails: a message that comes in pieces, one within the poll and one after it, arrives whole;
// a silent peer still times out; a peer that goes away is still named.
TEST(Protocol, APollingChannelReadsAndFailsAsASleepingOne) {
  int sv[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, sv), 0);
  protocol::Channel ch(sv[0]);
  ch.setSpin(protocol::kLockstepSpinUs);
  pb::ToAdit sent;
  sent.mutable_action()->add_states_entered("Forward");
  sent.mutable_action()->set_finished(true);
  std::string bytes;
  for (std::size_t v = sent.ByteSizeLong();; v >>= 7) {
    bytes.push_back(static_cast<char>((v & 0x7f) | (v > 0x7f ? 0x80 : 0)));
    if (v <= 0x7f) break;
  }
  bytes += sent.SerializeAsString();
  std::thread peer([&] {
    ASSERT_EQ(::write(sv[1], bytes.data(), 3), 3);               // within the poll
    std::this_thread::sleep_for(std::chrono::milliseconds(30));  // after it: the read sleeps
    ASSERT_EQ(::write(sv[1], bytes.data() + 3, bytes.size() - 3), static_cast<ssize_t>(bytes.size() - 3));
  });
  pb::ToAdit got;
  ch.receive(got, 5000, protocol::kMaxClientMessageBytes);
  peer.join();
  EXPECT_EQ(got.SerializeAsString(), sent.SerializeAsString());
  try {
    ch.receive(got, 50, protocol::kMaxClientMessageBytes);
    FAIL();
  } catch (const protocol::ProtocolError& e) {
    EXPECT_STREQ(e.what(), "no answer within 0.05 s");
  }
  ::close(sv[1]);
  try {
    ch.receive(got, 5000, protocol::kMaxClientMessageBytes);
    FAIL();
  } catch (const protocol::ProtocolError& e) {
    EXPECT_STREQ(e.what(), "the peer closed the connection");
  }
}

namespace {

// A step with a depth frame and an RGB frame with labels, the images' bytes all distinct.
autonomy::CompanionInput imageInput() {
  autonomy::CompanionInput in = sampleInput();
  autonomy::StampedColor c;
  c.image.width = 3;
  c.image.height = 2;
  for (int i = 0; i < 18; ++i) {
    c.image.rgb.push_back(static_cast<char>(i * 7));
    c.image.labels.push_back(static_cast<char>(200 - i));
  }
  in.rgb.push_back(c);
  return in;
}

void expectSameImages(const autonomy::CompanionInput& a, const autonomy::CompanionInput& b) {
  ASSERT_EQ(a.depth.size(), b.depth.size());
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  for (std::size_t i = 0; i < a.depth.size(); ++i) {
    const auto& x = a.depth[i].image.depth_m;
    const auto& y = b.depth[i].image.depth_m;
    ASSERT_EQ(x.size(), y.size());
    EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(float)), 0);
  }
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    EXPECT_EQ(a.rgb[i].image.rgb, b.rgb[i].image.rgb);
    EXPECT_EQ(a.rgb[i].image.labels, b.rgb[i].image.labels);
  }
}

}  // namespace

// Shared memory carries the same bytes as the socket: a step's images, placed in the file and
// read from a second, read-only mapping of it (as the client maps it), decode to the very
// bytes the inline step decodes to; with no room they go inline.
TEST(Protocol, SharedImagesCarryTheBytesTheSocketWould) {
  const autonomy::CompanionInput in = imageInput();
  pb::ToClient plain;
  protocol::encodeStep(in, plain);
  autonomy::CompanionInput want;
  protocol::decodeStep(reparsed(plain).step(), want);

  protocol::SharedImages file = protocol::SharedImages::create(1 << 16);
  pb::ToClient m;
  protocol::encodeStep(in, m, &file);
  EXPECT_TRUE(m.step().depth(0).depth_m().empty());
  EXPECT_TRUE(m.step().depth(0).has_depth_m_shared());
  EXPECT_TRUE(m.step().rgb(0).has_labels_shared());
  const protocol::SharedImages view = protocol::SharedImages::map(::dup(file.fd()), file.bytes());
  EXPECT_EQ(view.writable(), false);
  autonomy::CompanionInput got;
  protocol::decodeStep(reparsed(m).step(), got, &view);
  expectSameImages(got, want);

  protocol::SharedImages tiny = protocol::SharedImages::create(4096);  // room for the depth frame only
  std::vector<float> big(2000, 1.5f);
  autonomy::CompanionInput large = in;
  large.depth[0].image.width = 50;
  large.depth[0].image.height = 40;
  large.depth[0].image.depth_m = big;
  pb::ToClient mixed;
  protocol::encodeStep(large, mixed, &tiny);
  EXPECT_FALSE(mixed.step().depth(0).has_depth_m_shared());  // 8000 bytes: inline
  EXPECT_TRUE(mixed.step().rgb(0).has_rgb_shared());
  pb::ToClient inline_only;
  protocol::encodeStep(large, inline_only);
  autonomy::CompanionInput a, b;
  const protocol::SharedImages tiny_view = protocol::SharedImages::map(::dup(tiny.fd()), tiny.bytes());
  protocol::decodeStep(reparsed(mixed).step(), a, &tiny_view);
  protocol::decodeStep(reparsed(inline_only).step(), b);
  expectSameImages(a, b);
}

// A range outside the file, a range with no file, a file of another size or one that could be
// resized under adit: each refused by name.
TEST(Protocol, SharedImageRangesAreChecked) {
  protocol::SharedImages file = protocol::SharedImages::create(1 << 16);
  pb::ToClient m;
  protocol::encodeStep(imageInput(), m, &file);
  const protocol::SharedImages view = protocol::SharedImages::map(::dup(file.fd()), file.bytes());
  autonomy::CompanionInput out;
  try {
    protocol::decodeStep(m.step(), out);
    FAIL();
  } catch (const protocol::ProtocolError& e) {
    EXPECT_STREQ(e.what(), "step.depth.depth_m: a shared range, but no shared-images file was given");
  }
  pb::Step bad = m.step();
  bad.mutable_rgb(0)->mutable_labels_shared()->set_offset(~std::uint64_t{0} - 3);
  try {
    protocol::decodeStep(bad, out, &view);
    FAIL();
  } catch (const protocol::ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("step.rgb.labels: bytes 18446744073709551612 + 18 lie outside"),
              std::string::npos)
        << e.what();
  }
  try {
    protocol::SharedImages::map(::dup(file.fd()), 4096);
    FAIL();
  } catch (const protocol::ProtocolError& e) {
    EXPECT_STREQ(e.what(), "shared images: a file of 65536 bytes, announced as 4096");
  }
  const int unsealed = ::memfd_create("unsealed", MFD_CLOEXEC);
  ASSERT_GE(unsealed, 0);
  ASSERT_EQ(::ftruncate(unsealed, 4096), 0);
  try {
    protocol::SharedImages::map(unsealed, 4096);
    FAIL();
  } catch (const protocol::ProtocolError& e) {
    EXPECT_STREQ(e.what(), "shared images: the file is not sealed against resizing");
  }
  EXPECT_NE(::ftruncate(file.fd(), 100), 0);  // and adit's own file cannot shrink under its writes
}

// The file's descriptor travels with a message over the Unix socket, and a descriptor nobody
// takes is closed, not leaked.
TEST(Protocol, ADescriptorTravelsWithAMessage) {
  int sv[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, sv), 0);
  protocol::Channel adit(sv[0]), client(sv[1]);
  client.setSpin(protocol::kLockstepSpinUs);
  protocol::SharedImages file = protocol::SharedImages::create(8192);
  pb::ToClient m;
  m.mutable_images()->set_bytes(file.bytes());
  adit.send(m, file.fd());
  pb::ToClient got;
  client.receive(got, 5000, protocol::kMaxAditMessageBytes);
  ASSERT_TRUE(got.has_images());
  const int fd = client.takeFd();
  ASSERT_GE(fd, 0);
  EXPECT_NE(fd, file.fd());
  const protocol::SharedImages view = protocol::SharedImages::map(fd, got.images().bytes());
  file.reset();
  const char hello[] = "depth";
  ASSERT_EQ(file.place(hello, sizeof hello), 0);
  EXPECT_STREQ(reinterpret_cast<const char*>(view.data()), "depth");  // the same pages
  EXPECT_EQ(client.takeFd(), -1);
}
