#pragma once
// The lockstep loop: world physics at its fixed step, flight controller and mission at
// their rates, monitors over ground truth. Wires engine, autonomy and scripting together.
// A Simulation is one run: built from a ScenarioDef and RunOptions, advanced one physics
// tick at a time by tick(), ended by finish(). runScenario() does all three.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "autonomy/flight_controller.hpp"
#include "autonomy/inspection_planner.hpp"
#include "autonomy/sensor_frame.hpp"
#include "sim/monitors.hpp"
#include "sim/verdict.hpp"
#include "scripting/scenario_def.hpp"

namespace adit::autonomy {
class OnboardStack;
}

namespace adit {

struct TrajectoryRow {
  double t_s;
  Eigen::Vector3d p_WB_true, p_WB_est, p_WB_sp;  // the body in the world: true, estimated, setpoint
  Eigen::Quaterniond q_WB_true, q_WB_est;
  double yaw_sp_rad;
  const char* state;  // the mission step, or the planner's state during an autonomy step
};

struct MocapRow {  // one motion-capture sample of the ground truth
  double t_s;
  Eigen::Vector3d p_W;
  Eigen::Quaterniond q_WB;
};

struct SensorStats {
  int depth_frames_rendered = 0;  // of depth_frames, those someone used (the rest are not made)
  // Of those, the ones made whole: for an autonomy that reads every pixel, or for observers
  // (video, face coverage, a bag) besides the autonomy's grid.
  int depth_frames_whole = 0;
  int depth_frames = 0, detection_samples = 0, detections = 0, vio_samples = 0, imu_samples = 0;
  int vio_lost = 0;                   // VIO samples without tracking
  double depth_valid_fraction = 0.0;  // mean share of pixels with a return
  double vio_error_m = 0.0;           // |VIO - truth| at the end
  double distance_flown_m = 0.0;
  double render_s = 0.0;              // wall time spent rendering and post-processing cameras
  double estimate_error_max_m = 0.0;  // max |estimated - true position| while flying on the EKF
  int vio_rejected = 0;               // VIO updates the EKF's gate refused
};

// The planner's part of a run: its own stats as it kept them, and what the harness adds.
struct PlannerReport {
  bool ran = false;
  autonomy::PlannerStats stats;
  int people_tracks = 0, person_points_masked = 0;
  double path_length_m = 0.0;   // flown by the follower's setpoint
  double mission_time_s = 0.0;  // from the autonomy step's start to its end
  std::string final_state;
  // Wall time per FSM tick and per RRT solve.
  double tickMedian_s() const;
  double tickMax_s() const;
  double rrtMedian_s() const;
  double rrtMax_s() const;
};

// The companion computer of the run (docs/external-autonomy.md).
struct CompanionReport {
  bool present = false;   // a companion ran (adit's own stack or a client)
  bool external = false;  // in another process
  std::string name;       // what it called itself in its hello
  std::vector<std::string> command;
  int rate_hz = 0;
  long exchanges = 0;
  bool ground_truth = false;                           // it was given the true state: an evaluation client
  std::string exit;                                    // how the process ended
  std::string images;                                  // how a process got its images: "socket" or "shared memory"
  std::vector<std::pair<std::string, double>> values;  // each named value's latest number, by name
};

struct RunResult {
  Verdict verdict = Verdict::Error;
  std::string end_reason;
  bool input_error = false;      // the scenario's own code failed mid-run (exit 2): end_reason says where
  bool companion_error = false;  // the companion client failed (verdict error): end_reason says how
  CompanionReport companion;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t state_hash = 0;
  RunMetrics metrics;
  std::vector<ExpectationResult> expectations;
  std::vector<ContactEvent> contacts;
  std::vector<TrajectoryRow> trajectory;
  std::vector<MocapRow> mocap;  // when the scenario asks for mocap { }
  SensorStats sensors;
  int map_frames = 0;  // depth frames inserted into the map
  double map_s = 0.0;  // wall time spent mapping
  PlannerReport planner;
  double planner_s = 0.0;  // wall time in the planner (FSM, RRT, tracker)
  int video_frames = 0;
  double video_s = 0.0;  // wall time spent composing and encoding video
};

// What an observer of the run (a recorder: adit run --bag) sees after each tick. Read only,
// valid during the call: observing never changes the run (its state_hash is the same).
struct TickView {
  const World& world;
  const autonomy::SensorFrame& frame;       // what the sensors delivered this tick
  // This tick's whole depth frame when one was made (frame.depth may hold only the pixels the
  // autonomy reads: an observer records this one), else null.
  const autonomy::DepthImage* whole_depth;
  const autonomy::StateEstimate& estimate;  // what the flight controller flew on
  const autonomy::OnboardStack* stack;  // adit's own stack when it runs in this process, else null
  bool last;                            // the run has ended: the call from finish()
};

struct RunOptions {
  std::uint64_t seed = 1;
  double trajectory_rate_hz = 100.0;
  // Called about every `progress_every_s` of wall time with (sim time, duration, wall time).
  std::function<void(double, double, double)> progress;
  double progress_every_s = 1.0;
  // Video of the run (empty: none): 30 frames per second of simulated time.
  std::string video_path;
  int video_width = 1280, video_height = 720;
  // Where the onboard map goes at the end of the run (empty: not written).
  std::string map_path;
  // Render every depth frame, not only those the mapper, the planner, the coverage monitor
  // or the video use. The run is the same either way (each frame's noise has its own
  // stream); this only costs time. For benchmarks and the test that shows the sameness.
  bool render_all_depth = false;
  // The run's folder: a client's logs and its $ADIT_RUN_DIR (empty: the working folder).
  std::string run_dir;
  // Run adit's own onboard stack through the companion protocol in this process (the path
  // of adit-onboard), not in-process. The run is the same bit for bit.
  std::string onboard_process;
  // Wait for a client started by hand instead of starting the scenario's command; told the
  // address to give it. No answer timeout: the client may sit in a debugger.
  std::function<void(const std::string& address)> connect;
  // The companion process (onboard_process, connect) gets the evaluation channel: the true
  // state in every step (adit run --ground-truth; a scenario's client step says so itself).
  bool ground_truth = false;
  // Called after every tick, and once more from finish() (TickView::last).
  std::function<void(const TickView&)> observer;
};

// The airframe configuration the flight controller is set up with, from the vehicle file.
autonomy::AirframeDef airframeFor(const VehicleDef& v);
// The world's true state as the controller's input (drone { controller_state = "truth" }).
autonomy::StateEstimate truthEstimate(const World& w);

// One run of a scenario. `def` must outlive the Simulation. Constructing it builds the
// world (an InputError naming the scenario's line when the world cannot be built).
class Simulation {
 public:
  Simulation(const ScenarioDef& def, const RunOptions& opt);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  // One physics tick, through the loop's stages in the order of docs/architecture.md:
  // estimate, command, step the world, sense, onboard, observe, record, end reason.
  // Returns false once the run has ended (the mission completed, the duration was
  // reached, a crash, a blow-up, or an error in the scenario's own code).
  bool tick();
  // Ends the run: closes the video, writes the map, judges the expectations. Call once.
  RunResult finish();
  double time_s() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

RunResult runScenario(const ScenarioDef& def, const RunOptions& opt);

}  // namespace adit
