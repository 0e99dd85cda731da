// A companion computer in another process: a listening socket, the client started with its
// address in $ADIT_COMPANION, the protocol's hello, then one step and one action per
// exchange, each answer awaited at most the timeout.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "engine/errors.hpp"
#include "protocol/codec.hpp"
#include "sim/companion.hpp"

extern char** environ;

namespace adit {
namespace {

std::string errnoText() { return std::strerror(errno); }

// The program to run: a path as given (relative to the client's folder), else found on PATH.
std::string resolveProgram(const std::string& prog, const std::string& cwd) {
  namespace fs = std::filesystem;
  if (prog.find('/') != std::string::npos) {
    const fs::path p = fs::path(prog).is_absolute() ? fs::path(prog) : fs::path(cwd) / prog;
    return p.string();
  }
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    const fs::path p = fs::path(dir.empty() ? "." : dir) / prog;
    if (::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p.string();
    start = end + 1;
  }
  return "";
}

}  // namespace

std::string clientProgram(const std::string& name, const std::string& cwd) {
  const std::string prog = resolveProgram(name, cwd);
  if (prog.empty())
    throw InputError("autonomy.command[1]: '" + name + "' is not a program on PATH (" +
                     (std::getenv("PATH") ? std::getenv("PATH") : "") + ")");
  if (::access(prog.c_str(), X_OK) != 0)
    throw InputError("autonomy.command[1]: '" + prog + "' is not an executable file: " + errnoText());
  return prog;
}

namespace {

// The last line the client wrote to its stderr log, for the reason of a failed run.
std::string lastLine(const std::string& file) {
  std::ifstream f(file);
  std::string line, last;
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  if (last.size() > 300) last = last.substr(0, 300) + "...";
  return last;
}

std::string statusText(int st) {
  if (WIFEXITED(st)) return "exit status " + std::to_string(WEXITSTATUS(st));
  if (WIFSIGNALED(st))
    return std::string("killed by signal ") + std::to_string(WTERMSIG(st)) + " (" + strsignal(WTERMSIG(st)) + ")";
  return "status " + std::to_string(st);
}

}  // namespace

struct ProcessCompanion::Impl {
  ClientProcessSpec spec;
  std::string dir, sock_path, err_log, name;
  int listen_fd = -1;
  pid_t pid = -1;
  bool reaped = false;
  int status = 0;
  std::unique_ptr<protocol::Channel> ch;
  protocol::SharedImages images;  // the step's images, when the client maps them
  companion::ToClient to;
  companion::ToAdit from;
  bool finished = false;

  int timeoutMs() const { return spec.timeout_s > 0 ? static_cast<int>(spec.timeout_s * 1000.0 + 0.5) : -1; }
  // Starting up (an interpreter, its imports, a model to load) may take longer than an
  // answer: the connection and the hello get at least a minute.
  int startupMs() const { return spec.timeout_s > 0 ? std::max(timeoutMs(), 60000) : -1; }
  // Reaps the child if it has ended (within wait_ms); true if it has.
  bool ended(int wait_ms) {
    if (pid < 0 || reaped) return reaped;
    for (int waited = 0;; waited += 10) {
      const pid_t r = ::waitpid(pid, &status, WNOHANG);
      if (r == pid) return reaped = true;
      if (waited >= wait_ms) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // The reason a run ends for the client: what went wrong, then how the client ended.
  [[noreturn]] void fail(const std::string& what) {
    std::string why = "autonomy client " + name + ": " + what;
    if (pid >= 0) {
      if (ended(200)) why += "; the client ended with " + statusText(status);
      // Also while it is still ending (stopping what it started): what it said is the why.
      const std::string last = lastLine(err_log);
      if (!last.empty()) why += "; its last line on stderr: " + last;
    }
    throw CompanionError(why);
  }
  // A file with room for the images of a step (those of the cameras that run faster than the
  // client arrive several to a step), sent with the images message; each step writes it anew.
  void shareImages(const autonomy::CompanionConfig& c, const autonomy::ClientHello& h) {
    auto room = [&](const autonomy::CameraInfo& cam, std::size_t bytes_per_pixel, int every_nth) -> std::size_t {
      if (!cam.enabled || every_nth == 0 || h.rate_hz <= 0) return 0;
      const std::size_t per_step = static_cast<std::size_t>((cam.rate_hz + h.rate_hz - 1) / h.rate_hz + 1);
      return per_step * (static_cast<std::size_t>(cam.width) * cam.height * bytes_per_pixel + 64);
    };
    const std::size_t want = room(c.depth, sizeof(float), 1) + room(c.rgb, c.segmentation ? 6 : 3, h.rgb_every_nth);
    const std::size_t page = 4096, bytes = (std::max<std::size_t>(want, 1 << 20) + page - 1) / page * page;
    images = protocol::SharedImages::create(bytes);
    to.Clear();
    to.mutable_images()->set_bytes(bytes);
    ch->send(to, images.fd());
  }
  std::string listen() {
    if (spec.transport == "tcp") {
      listen_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      a.sin_port = 0;
      socklen_t len = sizeof a;
      if (listen_fd < 0 || ::bind(listen_fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
          ::listen(listen_fd, 1) != 0 || ::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
        throw IoError("autonomy client: cannot listen on localhost: " + errnoText());
      return "tcp:127.0.0.1:" + std::to_string(ntohs(a.sin_port));
    }
    const char* tmp = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmp && *tmp && std::strlen(tmp) < 60 ? tmp : "/tmp") + "/adit-companion-XXXXXX";
    if (::mkdtemp(tmpl.data()) == nullptr)
      throw IoError("autonomy client: cannot make a socket folder: " + errnoText());
    dir = tmpl;
    sock_path = dir + "/socket";
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::memcpy(a.sun_path, sock_path.c_str(), sock_path.size() + 1);
    listen_fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (listen_fd < 0 || ::bind(listen_fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::listen(listen_fd, 1) != 0)
      throw IoError("autonomy client: cannot listen on " + sock_path + ": " + errnoText());
    return "unix:" + sock_path;
  }
  void spawn(const std::string& address) {
    const std::string prog = clientProgram(spec.command[0], spec.cwd);
    // Everything the child needs is made before fork: only async-signal-safe calls after it.
    std::vector<std::string> env_s;
    for (char** e = environ; *e != nullptr; ++e)
      if (std::strncmp(*e, "ADIT_COMPANION=", 15) != 0 && std::strncmp(*e, "ADIT_RUN_DIR=", 13) != 0)
        env_s.emplace_back(*e);
    env_s.push_back("ADIT_COMPANION=" + address);
    if (!spec.run_dir.empty()) env_s.push_back("ADIT_RUN_DIR=" + std::filesystem::absolute(spec.run_dir).string());
    std::vector<char*> env, args;
    for (std::string& s : env_s) env.push_back(s.data());
    env.push_back(nullptr);
    std::vector<std::string> argv_s = spec.command;
    for (std::string& s : argv_s) args.push_back(s.data());
    args.push_back(nullptr);
    const std::string dir_run = spec.run_dir.empty() ? std::string(".") : spec.run_dir;
    err_log = dir_run + "/client.stderr.log";
    const int out = ::open((dir_run + "/client.stdout.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int err = ::open(err_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out < 0 || err < 0) {
      if (out >= 0) ::close(out);
      if (err >= 0) ::close(err);
      throw IoError("autonomy client: cannot write its logs in " + dir_run + ": " + errnoText());
    }
    const int devnull = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    const pid_t parent = ::getpid();
    const char* cwd = spec.cwd.empty() ? "." : spec.cwd.c_str();
    pid = ::fork();
    if (pid < 0) throw IoError("autonomy client: fork: " + errnoText());
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // it dies with the run, even on kill -9
      if (::getppid() != parent) ::_exit(127);
      if (devnull >= 0) ::dup2(devnull, 0);
      ::dup2(out, 1);
      ::dup2(err, 2);
      if (::chdir(cwd) != 0) {
        const char m[] = "adit: cannot enter the client's folder\n";
        (void)!::write(2, m, sizeof m - 1);
        ::_exit(127);
      }
      ::signal(SIGPIPE, SIG_DFL);
      ::execve(prog.c_str(), args.data(), env.data());
      const char m[] = "adit: exec of the client failed\n";
      (void)!::write(2, m, sizeof m - 1);
      ::_exit(127);
    }
    ::close(out);
    ::close(err);
    if (devnull >= 0) ::close(devnull);
  }
  // Waits for the client's connection; with a child, ends early when it exits.
  int accept() {
    const int limit = spec.command.empty() ? -1 : startupMs();
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      pollfd p{listen_fd, POLLIN, 0};
      const int r = ::poll(&p, 1, 50);
      if (r < 0 && errno != EINTR) fail("poll: " + errnoText());
      if (r > 0) {
        const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
        if (fd >= 0) {
          protocol::enlargeBuffers(fd);
          if (spec.transport == "tcp") {
            const int one = 1;
            ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
          }
          return fd;
        }
      }
      if (pid >= 0 && ended(0)) fail("it ended before connecting");
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (limit >= 0 && waited * 1000.0 > limit)
        fail("it did not connect within " + std::to_string(limit / 1000) + " s");
    }
  }
  void stop() {
    if (pid >= 0 && !ended(0)) {
      if (!ended(2000)) {
        ::kill(pid, SIGTERM);
        if (!ended(1000)) {
          ::kill(pid, SIGKILL);
          ended(5000);
        }
      }
    }
  }
  ~Impl() {
    ch.reset();
    if (pid >= 0 && !reaped) {
      ::kill(pid, SIGKILL);
      ended(5000);
    }
    if (listen_fd >= 0) ::close(listen_fd);
    if (!sock_path.empty()) ::unlink(sock_path.c_str());
    if (!dir.empty()) ::rmdir(dir.c_str());
  }
};

ProcessCompanion::ProcessCompanion(ClientProcessSpec spec) : impl_(std::make_unique<Impl>()) {
  impl_->spec = std::move(spec);
  impl_->name = impl_->spec.command.empty() ? std::string("(connected by hand)") : "'" + impl_->spec.command[0] + "'";
}

ProcessCompanion::~ProcessCompanion() = default;

autonomy::ClientHello ProcessCompanion::hello(const autonomy::CompanionConfig& config) {
  Impl& s = *impl_;
  address_ = s.listen();
  if (s.spec.command.empty()) {
    if (s.spec.on_listen) s.spec.on_listen(address_);
  } else {
    s.spawn(address_);
  }
  exit_text_ = "running";
  s.ch = std::make_unique<protocol::Channel>(s.accept());
  s.ch->setSpin(protocol::kLockstepSpinUs);
  try {
    protocol::encodeHello(config, s.to);
    s.ch->send(s.to);
    s.ch->receive(s.from, s.spec.command.empty() ? -1 : s.startupMs(), protocol::kMaxClientMessageBytes);
    autonomy::ClientHello h = protocol::decodeClientHello(s.from, config.physics_rate_hz);
    if (!h.name.empty()) s.name = "'" + h.name + "'";
    if (h.shared_images && s.spec.transport == "unix") s.shareImages(config, h);
    return h;
  } catch (const protocol::ProtocolError& e) {
    s.fail(std::string("in the hello: ") + e.what());
  }
}

autonomy::CompanionOutput ProcessCompanion::exchange(const autonomy::CompanionInput& in) {
  Impl& s = *impl_;
  try {
    protocol::encodeStep(in, s.to, s.images.fd() >= 0 ? &s.images : nullptr);
    s.ch->send(s.to);
    s.ch->receive(s.from, s.timeoutMs(), protocol::kMaxClientMessageBytes);
    return protocol::decodeAction(s.from);
  } catch (const protocol::ProtocolError& e) {
    char at[64];
    std::snprintf(at, sizeof at, " (the step at t = %.3f s)", in.t_us * 1e-6);
    s.fail(e.what() + std::string(at));
  }
}

bool ProcessCompanion::sharesImages() const { return impl_->images.fd() >= 0; }

void ProcessCompanion::finish(const std::string& reason) {
  Impl& s = *impl_;
  if (s.finished) return;
  s.finished = true;
  if (s.ch) {
    try {
      s.to.Clear();
      s.to.mutable_goodbye()->set_reason(reason);
      s.ch->send(s.to);
    } catch (const protocol::ProtocolError&) {  // gone already: stop() says how it ended
    }
  }
  s.stop();
  exit_text_ = s.pid < 0 ? "connected by hand" : s.reaped ? statusText(s.status) : "still running";
  s.ch.reset();
}

const MissionStepDef* checkClient(const ScenarioDef& def) {
  const MissionStepDef* step = clientStep(def);
  if (step != nullptr) {
    try {
      clientProgram(step->companion.command[0], std::filesystem::path(def.file).parent_path().string());
    } catch (const InputError& e) {
      throw InputError((step->where.empty() ? std::string() : step->where + ": ") + e.what());
    }
  }
  return step;
}

const MissionStepDef* clientStep(const ScenarioDef& def) {
  const MissionStepDef* client = nullptr;
  const MissionStepDef* builtin = nullptr;
  for (const MissionStepDef& m : def.mission) {
    if (m.kind != StepKind::Autonomy) continue;
    if (m.companion.command.empty()) {
      builtin = builtin ? builtin : &m;
    } else if (client == nullptr) {
      client = &m;
    } else if (!(client->companion == m.companion)) {
      throw InputError((m.where.empty() ? std::string() : m.where + ": ") +
                       "autonomy: a run has one companion client; this step's differs from the one at " +
                       client->where);
    }
  }
  if (client && builtin)
    throw InputError((builtin->where.empty() ? std::string() : builtin->where + ": ") +
                     "autonomy \"tunnel_inspection\": the mission also runs a client (" + client->where +
                     "); a run has one companion computer");
  return client;
}

}  // namespace adit
