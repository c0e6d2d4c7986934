#include "tools/process/process.hpp"

#include <fcntl.h>
#include <linux/close_range.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <thread>
#include <utility>

namespace swarm::process {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kPollInterval = std::chrono::milliseconds(10);

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

Clock::time_point deadline_after(Seconds s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(s);
}

/// waitpid without EINTR; `flags` 0 (block) or WNOHANG. Returns the pid, 0 (still running)
/// or -1 with errno.
pid_t wait_pid(pid_t pid, int* st, int flags) {
  pid_t r;
  while ((r = ::waitpid(pid, st, flags)) < 0 && errno == EINTR) {
  }
  return r;
}

/// The descriptors a child needs, opened (O_CLOEXEC) before fork; closed by the destructor.
struct ChildFds {
  int null_in = -1;
  int log = -1;              ///< -1: the parent's stderr
  int report[2] = {-1, -1};  ///< exec failure: the child writes its errno here
  ~ChildFds() {
    for (int fd : {null_in, log, report[0], report[1]}) {
      if (fd >= 0) ::close(fd);
    }
  }
  void close_fd(int& fd) {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

/// In the child, between fork and exec: async-signal-safe calls only. Never returns.
[[noreturn]] void exec_child(char* const* argv, const ChildFds& fds, int pass_fd, pid_t parent) {
  auto fail = [&]() {
    const int err = errno;
    [[maybe_unused]] const ssize_t w = ::write(fds.report[1], &err, sizeof err);
    ::_exit(127);
  };
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE}) ::sigaction(sig, &dfl, nullptr);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  const int out = fds.log >= 0 ? fds.log : STDERR_FILENO;
  if (::dup2(fds.null_in, STDIN_FILENO) < 0 || ::dup2(out, STDOUT_FILENO) < 0) fail();
  if (out != STDERR_FILENO && ::dup2(out, STDERR_FILENO) < 0) fail();
  // No descriptor of the parent leaks into the child but stdio and pass_fd (the report pipe
  // stays open until exec). Kernels before 5.11 lack CLOSE_RANGE_CLOEXEC: O_CLOEXEC then.
  ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
  if (pass_fd >= 0 && ::fcntl(pass_fd, F_SETFD, 0) < 0) fail();
  ::execv(argv[0], argv);
  fail();
  ::_exit(127);
}

}  // namespace

// ---- ExitStatus ---------------------------------------------------------------------------

bool ExitStatus::exited() const { return WIFEXITED(raw_); }
int ExitStatus::code() const { return WIFEXITED(raw_) ? WEXITSTATUS(raw_) : -1; }
bool ExitStatus::signaled() const { return WIFSIGNALED(raw_); }
int ExitStatus::signal() const { return WIFSIGNALED(raw_) ? WTERMSIG(raw_) : 0; }
int ExitStatus::shell_code() const { return signaled() ? 128 + signal() : code(); }

std::string ExitStatus::describe() const {
  if (exited()) return "exited with status " + std::to_string(code());
  if (signaled()) {
    std::string text = "killed by signal " + std::to_string(signal());
    if (const char* abbrev = sigabbrev_np(signal())) text += std::string(" (SIG") + abbrev + ")";
    return text;
  }
  return "ended with wait status " + std::to_string(raw_);
}

// ---- Child ----------------------------------------------------------------------------------

Child Child::spawn(const SpawnOptions& o) {
  if (o.argv.empty() || o.argv[0].empty()) throw std::invalid_argument("spawn: empty argv");
  if (o.pass_fd >= 0 && o.pass_fd <= STDERR_FILENO) {
    throw std::invalid_argument("spawn: pass_fd " + std::to_string(o.pass_fd) + " is a standard stream");
  }
  const std::string& exe = o.argv[0];
  // Everything the child needs is prepared here (no allocation after fork).
  std::vector<std::string> args = o.argv;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  ChildFds fds;
  if (!o.log.empty()) {
    std::error_code ec;
    if (o.log.has_parent_path()) std::filesystem::create_directories(o.log.parent_path(), ec);
    const int mode = O_WRONLY | O_CREAT | O_CLOEXEC | (o.append_log ? O_APPEND : O_TRUNC);
    fds.log = ::open(o.log.c_str(), mode, 0644);
    if (fds.log < 0) throw SpawnError("cannot write " + o.log.string() + ": " + errno_text(errno));
  }
  fds.null_in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (fds.null_in < 0 || ::pipe2(fds.report, O_CLOEXEC) != 0) {
    throw SpawnError("cannot start " + exe + ": " + errno_text(errno));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) exec_child(argv.data(), fds, o.pass_fd, parent);
  const int fork_errno = errno;
  fds.close_fd(fds.report[1]);
  if (pid < 0) throw SpawnError("cannot start " + exe + ": fork: " + errno_text(fork_errno));

  int child_errno = 0;
  ssize_t got;
  while ((got = ::read(fds.report[0], &child_errno, sizeof child_errno)) < 0 && errno == EINTR) {
  }
  if (got > 0) {  // exec (or the setup before it) failed; the child has exited
    int st = 0;
    wait_pid(pid, &st, 0);
    throw SpawnError("cannot start " + exe + ": " + errno_text(child_errno));
  }
  return Child(pid);
}

Child::Child(Child&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)), status_(std::exchange(other.status_, std::nullopt)) {}

Child& Child::operator=(Child&& other) noexcept {
  if (this != &other) {
    kill_and_reap();
    pid_ = std::exchange(other.pid_, -1);
    status_ = std::exchange(other.status_, std::nullopt);
  }
  return *this;
}

Child::~Child() { kill_and_reap(); }

void Child::kill_and_reap() noexcept {
  if (!running()) return;
  ::kill(pid_, SIGKILL);
  int st = 0;
  const pid_t r = wait_pid(pid_, &st, 0);
  status_ = ExitStatus(r == pid_ ? st : 0);
}

std::optional<ExitStatus> Child::poll() {
  if (!running()) return status_;
  int st = 0;
  const pid_t r = wait_pid(pid_, &st, WNOHANG);
  // ECHILD: reaped by someone else (SIGCHLD ignored); its status is lost, counted as 0.
  if (r == pid_ || (r < 0 && errno == ECHILD)) status_ = ExitStatus(r == pid_ ? st : 0);
  return status_;
}

std::optional<ExitStatus> Child::wait_for(Seconds timeout) {
  const auto deadline = deadline_after(timeout);
  for (;;) {
    if (poll()) return status_;
    if (Clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(kPollInterval);
  }
}

ExitStatus Child::wait() {
  if (!running()) {
    if (!status_) throw std::logic_error("wait: no child");
    return *status_;
  }
  int st = 0;
  const pid_t r = wait_pid(pid_, &st, 0);
  status_ = ExitStatus(r == pid_ ? st : 0);
  return *status_;
}

bool Child::signal(int sig) const {
  if (!running()) return false;
  return ::kill(pid_, sig) == 0;
}

ExitStatus Child::terminate(Seconds grace) {
  Child* self = this;
  terminate_all(std::span<Child* const>(&self, 1), grace);
  return wait();
}

void terminate_all(std::span<Child* const> children, Seconds grace,
                   const std::function<void(const Child&)>& on_sigkill) {
  for (Child* c : children) c->signal(SIGTERM);
  const auto deadline = deadline_after(grace);
  for (;;) {
    bool any = false;
    for (Child* c : children) any = !c->poll().has_value() || any;
    if (!any || Clock::now() >= deadline) break;
    std::this_thread::sleep_for(kPollInterval);
  }
  for (Child* c : children) {
    if (!c->running()) continue;
    if (on_sigkill) on_sigkill(*c);
    c->signal(SIGKILL);
  }
  for (Child* c : children) {
    if (c->running()) c->wait();
  }
}

// ---- helpers --------------------------------------------------------------------------------

DefaultSigchld::DefaultSigchld() {
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(SIGCHLD, &dfl, &old_);
}

DefaultSigchld::~DefaultSigchld() { ::sigaction(SIGCHLD, &old_, nullptr); }

bool is_executable(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0;
}

}  // namespace swarm::process
