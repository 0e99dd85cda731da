#include "protocol/codec.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <utility>

namespace adit::protocol {
namespace {

namespace pb = companion;
using autonomy::CompanionInput;

void put(pb::Vec3* to, const Eigen::Vector3d& v) {
  to->set_x(v.x());
  to->set_y(v.y());
  to->set_z(v.z());
}
void put(pb::Quat* to, const Eigen::Quaterniond& q) {
  to->set_w(q.w());
  to->set_x(q.x());
  to->set_y(q.y());
  to->set_z(q.z());
}
void put(pb::Pose* to, const Eigen::Isometry3d& T) {
  put(to->mutable_p(), Eigen::Vector3d(T.translation()));
  put(to->mutable_q(), Eigen::Quaterniond(T.rotation()));
}
void put(pb::Estimate* to, const autonomy::StateEstimate& x) {
  to->set_t_us(x.t_us);
  put(to->mutable_p_wb(), x.p_WB);
  put(to->mutable_v_wb(), x.v_WB);
  put(to->mutable_q_wb(), x.q_WB);
  put(to->mutable_w_wb_b(), x.w_WB_B);
  to->set_battery_voltage_v(x.battery_voltage_V);
}
void put(pb::Camera* to, const autonomy::CameraInfo& c) {
  to->set_enabled(c.enabled);
  to->set_rate_hz(static_cast<std::uint32_t>(c.rate_hz));
  to->set_width(static_cast<std::uint32_t>(c.width));
  to->set_height(static_cast<std::uint32_t>(c.height));
  to->set_fx(c.fx);
  to->set_fy(c.fy);
  to->set_cx(c.cx);
  to->set_cy(c.cy);
  to->set_min_range_m(c.min_range_m);
  to->set_max_range_m(c.max_range_m);
  put(to->mutable_t_bc(), c.T_BC);
}

Eigen::Vector3d get(const pb::Vec3& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Quaterniond get(const pb::Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }
// An absent quaternion is the identity (proto3 gives zeros).
Eigen::Quaterniond getQ(bool has, const pb::Quat& q) { return has ? get(q) : Eigen::Quaterniond::Identity(); }
Eigen::Isometry3d get(const pb::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = getQ(p.has_q(), p.q()).toRotationMatrix();
  T.translation() = get(p.p());
  return T;
}
autonomy::StateEstimate get(const pb::Estimate& e) {
  autonomy::StateEstimate x;
  x.t_us = e.t_us();
  x.p_WB = get(e.p_wb());
  x.v_WB = get(e.v_wb());
  x.q_WB = getQ(e.has_q_wb(), e.q_wb());
  x.w_WB_B = get(e.w_wb_b());
  x.battery_voltage_V = e.battery_voltage_v();
  return x;
}
autonomy::CameraInfo get(const pb::Camera& c, const char* name) {
  autonomy::CameraInfo i;
  i.name = name;
  i.enabled = c.enabled();
  i.rate_hz = static_cast<int>(c.rate_hz());
  i.width = static_cast<int>(c.width());
  i.height = static_cast<int>(c.height());
  i.fx = c.fx();
  i.fy = c.fy();
  i.cx = c.cx();
  i.cy = c.cy();
  i.min_range_m = c.min_range_m();
  i.max_range_m = c.max_range_m();
  i.T_BC = get(c.t_bc());
  return i;
}

// What a depth and an RGB image share: the time, the frame number, the size, the intrinsics.
template <class Message, class Image>
void putImageHeader(Message* m, const Image& im) {
  m->set_t_us(im.t_us);
  m->set_seq(im.seq);
  m->set_width(static_cast<std::uint32_t>(im.width));
  m->set_height(static_cast<std::uint32_t>(im.height));
  m->set_fx(im.fx);
  m->set_fy(im.fy);
  m->set_cx(im.cx);
  m->set_cy(im.cy);
}
template <class Message, class Image>
void getImageHeader(const Message& m, Image& im) {
  im.t_us = m.t_us();
  im.seq = m.seq();
  im.width = static_cast<int>(m.width());
  im.height = static_cast<int>(m.height());
  im.fx = m.fx();
  im.fy = m.fy();
  im.cx = m.cx();
  im.cy = m.cy();
}

// The checks of what a client sends: each failure names the field.
[[noreturn]] void bad(const std::string& field, const std::string& what) { throw ProtocolError(field + ": " + what); }
double finite(const std::string& field, double v) {
  if (!std::isfinite(v)) bad(field, "not a finite number");
  return v;
}
Eigen::Vector3d finite(const std::string& field, const pb::Vec3& v) {
  return {finite(field + ".x", v.x()), finite(field + ".y", v.y()), finite(field + ".z", v.z())};
}
std::string name(const std::string& field, const std::string& s) {
  if (s.empty()) bad(field, "empty");
  if (s.size() > kMaxNameChars) bad(field, "longer than " + std::to_string(kMaxNameChars) + " characters");
  for (unsigned char c : s)
    if (c < 0x20 || c == 0x7f) bad(field, "contains a control character");
  return s;
}

// An image's bytes: into the shared-images file when there is one and it has room, else inline.
// `ref` gives the message's range field, called only when the bytes are placed (a range that
// is present means shared).
template <class Ref>
void putBytes(const void* bytes, std::size_t n, SharedImages* shared, std::string* inline_bytes, Ref ref) {
  const long long at = shared != nullptr && n > 0 ? shared->place(bytes, n) : -1;
  if (at < 0) {
    inline_bytes->assign(static_cast<const char*>(bytes), n);
    return;
  }
  pb::Shared* r = ref();
  r->set_offset(static_cast<std::uint64_t>(at));
  r->set_bytes(n);
}

// The step's images and detections, each with the estimate it arrived at.
void putImages(const CompanionInput& in, pb::Step* s, SharedImages* shared) {
  if (shared != nullptr) shared->reset();  // the client answered the last step: it has read it
  for (const autonomy::StampedDepth& d : in.depth) {
    pb::Depth* m = s->add_depth();
    const autonomy::DepthImage& im = d.image;
    putImageHeader(m, im);
    m->set_min_range_m(im.min_range_m);
    m->set_max_range_m(im.max_range_m);
    put(m->mutable_t_bc(), im.T_BC);
    if (im.pixel_stride > 1) m->set_pixel_stride(static_cast<std::uint32_t>(im.pixel_stride));
    static_assert(sizeof(float) == 4, "float32 pixels");
    putBytes(im.depth_m.data(), im.depth_m.size() * sizeof(float), shared, m->mutable_depth_m(),
             [m] { return m->mutable_depth_m_shared(); });
    put(m->mutable_x(), d.x);
    m->set_pose_valid(d.pose_valid);
  }
  for (const autonomy::StampedColor& d : in.rgb) {
    pb::Color* m = s->add_rgb();
    const autonomy::ColorImage& im = d.image;
    putImageHeader(m, im);
    put(m->mutable_t_bc(), im.T_BC);
    putBytes(im.rgb.data(), im.rgb.size(), shared, m->mutable_rgb(), [m] { return m->mutable_rgb_shared(); });
    putBytes(im.labels.data(), im.labels.size(), shared, m->mutable_labels(),
             [m] { return m->mutable_labels_shared(); });
    put(m->mutable_x(), d.x);
    m->set_pose_valid(d.pose_valid);
  }
  for (const autonomy::StampedDetections& d : in.detections) {
    pb::Detections* m = s->add_detections();
    m->set_t_us(d.sample.t_us);
    put(m->mutable_t_bc(), d.sample.T_BC);
    for (const autonomy::Detection& k : d.sample.detections) {
      pb::Detection* p = m->add_detections();
      p->set_azimuth_rad(k.azimuth_rad);
      p->set_elevation_rad(k.elevation_rad);
      p->set_range_m(k.range_m);
      p->set_height_m(k.height_m);
      p->set_confidence(k.confidence);
    }
    put(m->mutable_x(), d.x);
    m->set_pose_valid(d.pose_valid);
  }
}

}  // namespace

void encodeHello(const autonomy::CompanionConfig& c, pb::ToClient& out) {
  out.Clear();
  pb::Hello* h = out.mutable_hello();
  h->set_protocol_version(c.protocol_version);
  h->set_scenario(c.scenario);
  h->set_seed(c.seed);
  h->set_physics_rate_hz(c.physics_rate_hz);
  h->set_mass_kg(c.mass_kg);
  h->set_max_thrust_n(c.max_thrust_N);
  h->set_max_speed_xy_mps(c.max_speed_xy_mps);
  h->set_max_speed_up_mps(c.max_speed_up_mps);
  h->set_max_speed_down_mps(c.max_speed_down_mps);
  h->set_max_tilt_deg(c.max_tilt_deg);
  h->set_imu_rate_hz(static_cast<std::uint32_t>(c.imu_rate_hz));
  h->set_vio_rate_hz(static_cast<std::uint32_t>(c.vio_rate_hz));
  h->set_compass_rate_hz(static_cast<std::uint32_t>(c.compass_rate_hz));
  h->set_battery_rate_hz(static_cast<std::uint32_t>(c.battery_rate_hz));
  h->set_detector_rate_hz(static_cast<std::uint32_t>(c.detector_rate_hz));
  put(h->mutable_depth(), c.depth);
  put(h->mutable_rgb(), c.rgb);
  put(h->mutable_home_w(), c.home_W);
  h->set_home_yaw_rad(c.home_yaw_rad);
  h->set_ground_truth(c.ground_truth);
  h->set_segmentation(c.segmentation);
  for (const auto& [n, v] : c.parameters) {
    pb::Parameter* p = h->add_parameters();
    p->set_name(n);
    p->set_value(v);
  }
}

void encodeStep(const CompanionInput& in, pb::ToClient& out, SharedImages* shared) {
  pb::Step* s = out.mutable_step();  // Clear() keeps the repeated fields' storage for reuse
  s->Clear();
  s->set_t_us(in.t_us);
  put(s->mutable_x(), in.x);
  pb::FcStatus* st = s->mutable_status();
  st->set_armed(in.status.armed);
  st->set_landed(in.status.landed);
  st->set_offboard(in.status.offboard);
  st->set_estimate_valid(in.status.estimate_valid);
  st->set_battery_voltage_v(in.status.battery_voltage_V);
  st->set_battery_remaining(in.status.battery_remaining);
  for (const autonomy::ImuSample& i : in.imu) {
    pb::Imu* m = s->add_imu();
    m->set_t_us(i.t_us);
    put(m->mutable_accel_b(), i.accel_B);
    put(m->mutable_gyro_b(), i.gyro_B);
  }
  for (const autonomy::VioSample& v : in.vio) {
    pb::Vio* m = s->add_vio();
    m->set_t_us(v.t_us);
    m->set_tracking(v.tracking);
    put(m->mutable_p_wb(), v.p_WB);
    put(m->mutable_v_wb(), v.v_WB);
    put(m->mutable_q_wb(), v.q_WB);
  }
  for (const autonomy::CompassSample& c : in.compass) {
    pb::Compass* m = s->add_compass();
    m->set_t_us(c.t_us);
    m->set_heading_rad(c.heading_rad);
  }
  for (const autonomy::BatterySample& b : in.battery) {
    pb::Battery* m = s->add_battery();
    m->set_t_us(b.t_us);
    m->set_voltage_v(b.voltage_V);
    m->set_current_a(b.current_A);
  }
  putImages(in, s, shared);
  if (in.has_truth) {
    pb::GroundTruth* g = s->mutable_truth();
    put(g->mutable_p_wb(), in.truth.p_WB);
    put(g->mutable_v_wb(), in.truth.v_WB);
    put(g->mutable_q_wb(), in.truth.q_WB);
  } else {
    s->clear_truth();
  }
}

autonomy::ClientHello decodeClientHello(const pb::ToAdit& m, std::uint32_t physics_rate_hz) {
  if (!m.has_hello()) bad("hello", "the client's first message must be its hello");
  const pb::ClientHello& h = m.hello();
  if (h.protocol_version() != autonomy::kCompanionProtocolVersion)
    bad("hello.protocol_version", "the client speaks protocol version " + std::to_string(h.protocol_version()) +
                                      ", adit speaks version " + std::to_string(autonomy::kCompanionProtocolVersion));
  autonomy::ClientHello c;
  c.name = h.name().empty() ? std::string("client") : name("hello.name", h.name());
  if (h.rate_hz() < 1 || h.rate_hz() > physics_rate_hz)
    bad("hello.rate_hz",
        "expected 1.." + std::to_string(physics_rate_hz) + " exchanges per second, got " + std::to_string(h.rate_hz()));
  c.rate_hz = static_cast<int>(h.rate_hz());
  if (h.depth_every_nth() > 1000000) bad("hello.depth_every_nth", "expected 0..1000000");
  c.depth_every_nth = static_cast<int>(h.depth_every_nth());
  if (h.depth_pixel_stride() > 64) bad("hello.depth_pixel_stride", "expected 0..64 (0 or 1: every pixel)");
  c.depth_pixel_stride = static_cast<int>(h.depth_pixel_stride());
  if (h.rgb_every_nth() > 1000000) bad("hello.rgb_every_nth", "expected 0..1000000");
  c.rgb_every_nth = static_cast<int>(h.rgb_every_nth());
  c.shared_images = h.shared_images();
  return c;
}

autonomy::CompanionOutput decodeAction(const pb::ToAdit& m) {
  if (!m.has_action()) bad("action", "expected an action in answer to a step");
  const pb::Action& a = m.action();
  autonomy::CompanionOutput o;
  if (a.has_setpoint()) {
    const pb::Setpoint& s = a.setpoint();
    autonomy::Setpoint& sp = o.setpoint;
    o.has_setpoint = true;
    switch (s.form()) {
      case pb::Setpoint::POSITION:
        sp.form = autonomy::SetpointForm::Position;
        sp.p_WB = finite("action.setpoint.p_WB", s.p_wb());
        sp.v_ff_WB = finite("action.setpoint.v_WB", s.v_wb());
        sp.a_ff_WB = finite("action.setpoint.a_WB", s.a_wb());
        sp.yaw_rad = finite("action.setpoint.yaw_rad", s.yaw_rad());
        break;
      case pb::Setpoint::VELOCITY:
        sp.form = autonomy::SetpointForm::Velocity;
        sp.v_ff_WB = finite("action.setpoint.v_WB", s.v_wb());
        sp.yaw_rate_radps = finite("action.setpoint.yaw_rate_radps", s.yaw_rate_radps());
        break;
      case pb::Setpoint::ATTITUDE: {
        sp.form = autonomy::SetpointForm::Attitude;
        const pb::Quat& q = s.q_wb();
        const Eigen::Vector4d c(finite("action.setpoint.q_WB.w", q.w()), finite("action.setpoint.q_WB.x", q.x()),
                                finite("action.setpoint.q_WB.y", q.y()), finite("action.setpoint.q_WB.z", q.z()));
        if (std::abs(c.norm() - 1.0) > 1e-3) bad("action.setpoint.q_WB", "not a unit quaternion");
        sp.q_WB = Eigen::Quaterniond(c[0], c[1], c[2], c[3]);
        sp.thrust = finite("action.setpoint.thrust", s.thrust());
        if (sp.thrust < 0 || sp.thrust > 1) bad("action.setpoint.thrust", "expected 0..1 of full thrust");
        break;
      }
      default: bad("action.setpoint.form", "unknown form " + std::to_string(static_cast<int>(s.form())));
    }
  }
  switch (a.command()) {
    case pb::Action::NONE: o.command = autonomy::VehicleCommand::None; break;
    case pb::Action::ARM: o.command = autonomy::VehicleCommand::Arm; break;
    case pb::Action::DISARM: o.command = autonomy::VehicleCommand::Disarm; break;
    case pb::Action::LAND: o.command = autonomy::VehicleCommand::Land; break;
    default: bad("action.command", "unknown command " + std::to_string(static_cast<int>(a.command())));
  }
  o.finished = a.finished();
  if (a.states_entered_size() > kMaxStatesPerAction)
    bad("action.states_entered", "more than " + std::to_string(kMaxStatesPerAction) + " states in one action");
  for (int i = 0; i < a.states_entered_size(); ++i)
    o.states_entered.push_back(name("action.states_entered[" + std::to_string(i) + "]", a.states_entered(i)));
  if (a.values_size() > kMaxValuesPerAction)
    bad("action.values", "more than " + std::to_string(kMaxValuesPerAction) + " values in one action");
  for (int i = 0; i < a.values_size(); ++i) {
    const std::string f = "action.values[" + std::to_string(i) + "]";
    o.values.emplace_back(name(f + ".name", a.values(i).name()), finite(f + ".number", a.values(i).number()));
  }
  o.want_all_depth = a.want_all_depth();
  return o;
}

autonomy::CompanionConfig decodeHello(const pb::Hello& h) {
  autonomy::CompanionConfig c;
  c.protocol_version = h.protocol_version();
  c.scenario = h.scenario();
  c.seed = h.seed();
  c.physics_rate_hz = h.physics_rate_hz();
  c.mass_kg = h.mass_kg();
  c.max_thrust_N = h.max_thrust_n();
  c.max_speed_xy_mps = h.max_speed_xy_mps();
  c.max_speed_up_mps = h.max_speed_up_mps();
  c.max_speed_down_mps = h.max_speed_down_mps();
  c.max_tilt_deg = h.max_tilt_deg();
  c.imu_rate_hz = static_cast<int>(h.imu_rate_hz());
  c.vio_rate_hz = static_cast<int>(h.vio_rate_hz());
  c.compass_rate_hz = static_cast<int>(h.compass_rate_hz());
  c.battery_rate_hz = static_cast<int>(h.battery_rate_hz());
  c.detector_rate_hz = static_cast<int>(h.detector_rate_hz());
  c.depth = get(h.depth(), "depth");
  c.rgb = get(h.rgb(), "rgb");
  c.home_W = get(h.home_w());
  c.home_yaw_rad = h.home_yaw_rad();
  c.ground_truth = h.ground_truth();
  c.segmentation = h.segmentation();
  for (const pb::Parameter& p : h.parameters()) c.parameters.emplace_back(p.name(), p.value());
  return c;
}

namespace {

// An image's bytes: inline, or a range of the shared-images file (checked against its size).
std::pair<const char*, std::size_t> bytesOf(const std::string& inline_bytes, const pb::Shared& ref, bool has_ref,
                                            const SharedImages* shared, const char* field) {
  if (!has_ref) return {inline_bytes.data(), inline_bytes.size()};
  if (shared == nullptr || shared->data() == nullptr)
    throw ProtocolError(std::string(field) + ": a shared range, but no shared-images file was given");
  if (ref.offset() > shared->bytes() || ref.bytes() > shared->bytes() - ref.offset())
    throw ProtocolError(std::string(field) + ": bytes " + std::to_string(ref.offset()) + " + " +
                        std::to_string(ref.bytes()) + " lie outside the shared-images file of " +
                        std::to_string(shared->bytes()));
  return {reinterpret_cast<const char*>(shared->data()) + ref.offset(), static_cast<std::size_t>(ref.bytes())};
}

}  // namespace

autonomy::CompanionConfig receiveHello(Channel& ch, pb::ToClient& in, const std::string& client) {
  ch.receive(in, -1, kMaxAditMessageBytes);
  if (!in.has_hello()) throw ProtocolError("the first message is not a hello");
  const autonomy::CompanionConfig config = decodeHello(in.hello());
  if (config.protocol_version != autonomy::kCompanionProtocolVersion)
    throw ProtocolError("adit speaks protocol version " + std::to_string(config.protocol_version) + ", " + client +
                        " speaks version " + std::to_string(autonomy::kCompanionProtocolVersion));
  return config;
}

bool receiveStep(Channel& ch, pb::ToClient& in, CompanionInput& step, SharedImages& images) {
  for (;;) {
    ch.receive(in, -1, kMaxAditMessageBytes);
    if (in.has_goodbye()) return false;
    if (in.has_images()) {
      images = SharedImages::map(ch.takeFd(), in.images().bytes());
      continue;
    }
    if (!in.has_step()) throw ProtocolError("expected a step or a goodbye");
    decodeStep(in.step(), step, &images);
    return true;
  }
}

void decodeStep(const pb::Step& s, CompanionInput& in, const SharedImages* shared) {
  in.clearSamples();
  in.t_us = s.t_us();
  in.x = get(s.x());
  const pb::FcStatus& st = s.status();
  in.status.armed = st.armed();
  in.status.landed = st.landed();
  in.status.offboard = st.offboard();
  in.status.estimate_valid = st.estimate_valid();
  in.status.battery_voltage_V = st.battery_voltage_v();
  in.status.battery_remaining = st.battery_remaining();
  for (const pb::Imu& m : s.imu()) in.imu.push_back({m.t_us(), get(m.accel_b()), get(m.gyro_b())});
  for (const pb::Vio& m : s.vio())
    in.vio.push_back({m.t_us(), m.tracking(), get(m.p_wb()), get(m.v_wb()), getQ(m.has_q_wb(), m.q_wb())});
  for (const pb::Compass& m : s.compass()) in.compass.push_back({m.t_us(), m.heading_rad()});
  for (const pb::Battery& m : s.battery()) in.battery.push_back({m.t_us(), m.voltage_v(), m.current_a()});
  for (const pb::Depth& m : s.depth()) {
    autonomy::StampedDepth d;
    autonomy::DepthImage& im = d.image;
    getImageHeader(m, im);
    const auto [px, n] = bytesOf(m.depth_m(), m.depth_m_shared(), m.has_depth_m_shared(), shared, "step.depth.depth_m");
    if (n != static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * sizeof(float))
      throw ProtocolError("step.depth.depth_m: " + std::to_string(n) + " bytes for a " + std::to_string(im.width) +
                          " x " + std::to_string(im.height) + " image");
    im.min_range_m = m.min_range_m();
    im.max_range_m = m.max_range_m();
    im.T_BC = get(m.t_bc());
    if (m.pixel_stride() > 64) throw ProtocolError("step.depth.pixel_stride: expected 0..64");
    im.pixel_stride = std::max(1, static_cast<int>(m.pixel_stride()));
    im.depth_m.resize(n / sizeof(float));
    if (n > 0) std::memcpy(im.depth_m.data(), px, n);
    d.x = get(m.x());
    d.pose_valid = m.pose_valid();
    in.depth.push_back(std::move(d));
  }
  for (const pb::Color& m : s.rgb()) {
    autonomy::StampedColor d;
    autonomy::ColorImage& im = d.image;
    getImageHeader(m, im);
    const std::size_t want = 3 * static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height);
    const auto [rgb, n] = bytesOf(m.rgb(), m.rgb_shared(), m.has_rgb_shared(), shared, "step.rgb.rgb");
    const auto [labels, k] = bytesOf(m.labels(), m.labels_shared(), m.has_labels_shared(), shared, "step.rgb.labels");
    if (n != want || (k != 0 && k != want))
      throw ProtocolError("step.rgb: " + std::to_string(n) + " bytes for a " + std::to_string(im.width) + " x " +
                          std::to_string(im.height) + " image");
    im.T_BC = get(m.t_bc());
    im.rgb.assign(rgb, rgb + n);
    im.labels.assign(labels, labels + k);
    d.x = get(m.x());
    d.pose_valid = m.pose_valid();
    in.rgb.push_back(std::move(d));
  }
  for (const pb::Detections& m : s.detections()) {
    autonomy::StampedDetections d;
    d.sample.t_us = m.t_us();
    d.sample.T_BC = get(m.t_bc());
    for (const pb::Detection& k : m.detections())
      d.sample.detections.push_back({k.azimuth_rad(), k.elevation_rad(), k.range_m(), k.height_m(), k.confidence()});
    d.x = get(m.x());
    d.pose_valid = m.pose_valid();
    in.detections.push_back(std::move(d));
  }
  in.has_truth = s.has_truth();
  if (in.has_truth) {
    in.truth.p_WB = get(s.truth().p_wb());
    in.truth.v_WB = get(s.truth().v_wb());
    in.truth.q_WB = getQ(s.truth().has_q_wb(), s.truth().q_wb());
  }
}

void encodeClientHello(const autonomy::ClientHello& c, pb::ToAdit& out) {
  out.Clear();
  pb::ClientHello* h = out.mutable_hello();
  h->set_protocol_version(c.protocol_version);
  h->set_name(c.name);
  h->set_rate_hz(static_cast<std::uint32_t>(c.rate_hz));
  h->set_depth_every_nth(static_cast<std::uint32_t>(c.depth_every_nth));
  h->set_depth_pixel_stride(static_cast<std::uint32_t>(c.depth_pixel_stride));
  h->set_rgb_every_nth(static_cast<std::uint32_t>(c.rgb_every_nth));
  h->set_shared_images(c.shared_images);
}

void encodeAction(const autonomy::CompanionOutput& o, pb::ToAdit& out) {
  out.Clear();
  pb::Action* a = out.mutable_action();
  if (o.has_setpoint) {
    const autonomy::Setpoint& sp = o.setpoint;
    pb::Setpoint* s = a->mutable_setpoint();
    s->set_form(sp.form == autonomy::SetpointForm::Velocity   ? pb::Setpoint::VELOCITY
                : sp.form == autonomy::SetpointForm::Attitude ? pb::Setpoint::ATTITUDE
                                                              : pb::Setpoint::POSITION);
    put(s->mutable_p_wb(), sp.p_WB);
    put(s->mutable_v_wb(), sp.v_ff_WB);
    put(s->mutable_a_wb(), sp.a_ff_WB);
    s->set_yaw_rad(sp.yaw_rad);
    s->set_yaw_rate_radps(sp.yaw_rate_radps);
    put(s->mutable_q_wb(), sp.q_WB);
    s->set_thrust(sp.thrust);
  }
  a->set_command(o.command == autonomy::VehicleCommand::Arm      ? pb::Action::ARM
                 : o.command == autonomy::VehicleCommand::Disarm ? pb::Action::DISARM
                 : o.command == autonomy::VehicleCommand::Land   ? pb::Action::LAND
                                                                 : pb::Action::NONE);
  a->set_finished(o.finished);
  for (const std::string& s : o.states_entered) a->add_states_entered(s);
  for (const auto& [n, v] : o.values) {
    pb::Value* p = a->add_values();
    p->set_name(n);
    p->set_number(v);
  }
  a->set_want_all_depth(o.want_all_depth);
}

}  // namespace adit::protocol
