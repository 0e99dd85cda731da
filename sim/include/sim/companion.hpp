#pragma once
// The companion computer as a run sees it (docs/external-autonomy.md): adit's own onboard
// stack in-process, or a client process over the wire protocol. The run collects the
// sensor samples between exchanges, exchanges at the client's rate in lockstep, and flies
// the setpoint of the latest exchange.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "autonomy/companion.hpp"
#include "autonomy/onboard_stack.hpp"
#include "scripting/scenario_def.hpp"

namespace adit {

// The companion failed (crashed, hung, closed its socket, sent something malformed or
// refused by the protocol): the run ends with verdict error and this reason.
struct CompanionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Companion {
 public:
  virtual ~Companion() = default;
  // Throws CompanionError.
  virtual autonomy::ClientHello hello(const autonomy::CompanionConfig& config) = 0;
  virtual autonomy::CompanionOutput exchange(const autonomy::CompanionInput& in) = 0;
  // The run is over (said once; a process gets its goodbye and is stopped).
  virtual void finish(const std::string& reason) {}
  // adit's own stack when it runs in this process (its map and planner feed the report).
  virtual const autonomy::OnboardStack* localStack() const { return nullptr; }
};

// adit's onboard stack, built from the configuration's parameters (as `adit-onboard` builds it).
class InProcessCompanion : public Companion {
 public:
  autonomy::ClientHello hello(const autonomy::CompanionConfig& config) override;
  autonomy::CompanionOutput exchange(const autonomy::CompanionInput& in) override;
  const autonomy::OnboardStack* localStack() const override { return stack_.get(); }

 private:
  std::unique_ptr<autonomy::OnboardStack> stack_;
};

// The configuration the companion is told of in the hello. `plan`: the mission has an
// autonomy step for adit's own planner.
autonomy::CompanionConfig companionConfig(const ScenarioDef& def, std::uint64_t seed, bool plan);

}  // namespace adit

namespace adit {

// How a client process is started and spoken to.
struct ClientProcessSpec {
  std::vector<std::string> command;  // empty: wait for a client started by hand (adit run --connect)
  std::string cwd;                   // where the command runs (the scenario's folder)
  std::string run_dir;               // client.stdout.log, client.stderr.log; $ADIT_RUN_DIR
  std::string transport = "unix";    // "unix" or "tcp"
  double timeout_s = 10.0;           // wall time per answer; 0: none
  // With no command: told the address to give the client (adit run --connect prints it).
  std::function<void(const std::string& address)> on_listen;
};

// A client in another process, over the companion protocol: started for the run (or
// waited for), in lockstep, stopped at the end. A client that does not answer within the
// timeout, exits, closes its socket or sends something malformed ends the run with a
// CompanionError saying which.
class ProcessCompanion : public Companion {
 public:
  explicit ProcessCompanion(ClientProcessSpec spec);
  ~ProcessCompanion() override;
  autonomy::ClientHello hello(const autonomy::CompanionConfig& config) override;
  autonomy::CompanionOutput exchange(const autonomy::CompanionInput& in) override;
  void finish(const std::string& reason) override;
  // How the client ended ("exit status 0", "killed by signal 9", "still running"), for the report.
  std::string exitText() const { return exit_text_; }
  const std::string& address() const { return address_; }
  // The client maps the step's images from shared memory (it asked, over a Unix socket).
  bool sharesImages() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string address_, exit_text_ = "not started";
};

// The autonomy step with a client in the mission, if any (all must be the same client; a
// mission may not mix one with the built-in stack): throws InputError naming the step.
const MissionStepDef* clientStep(const ScenarioDef& def);
// clientStep(), and its program must be found and executable: InputError naming the step.
const MissionStepDef* checkClient(const ScenarioDef& def);
// The client's program: a path (relative to cwd) or a name on PATH; InputError if neither.
std::string clientProgram(const std::string& name, const std::string& cwd);

}  // namespace adit
