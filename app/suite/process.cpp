#include "app/suite/process.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

extern char** environ;

namespace valo::suite {
namespace {

// posix_spawn's attributes and file actions, released on every path.
struct SpawnSetup {
  posix_spawnattr_t attr;
  posix_spawn_file_actions_t actions;
  SpawnSetup() {
    posix_spawnattr_init(&attr);
    posix_spawn_file_actions_init(&actions);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

// While programs run, SIGINT, SIGTERM and SIGHUP to valo kill their process groups first (each
// has its own, so a ^C at the terminal does not reach it), then do what they did before (remove
// valo's temporaries and end it: scene/atomic_file.hpp). A suite runs programs on several
// threads at once, so the running groups are fixed slots a handler can read (no allocation, no
// locks; only async-signal-safe calls in it), and the handler is installed once, for the rest of
// the process: with no group running it only chains.
constexpr int kForwarded[] = {SIGINT, SIGTERM, SIGHUP};
constexpr pid_t kStarting = -1;  // a slot whose program is being started: its group is not known yet
std::array<std::atomic<pid_t>, 64> runningGroups{};
struct sigaction previous[3];

extern "C" void killGroupsThenChain(int signal) {
  for (std::atomic<pid_t>& slot : runningGroups) {
    // A program being started is waited for (its thread has these signals blocked until its
    // group is in the slot, so that thread is not this one), at most a second.
    pid_t group = slot.load();
    for (int waited = 0; group == kStarting && waited < 1000; ++waited) {
      const timespec millisecond{0, 1000000};
      nanosleep(&millisecond, nullptr);
      group = slot.load();
    }
    if (group > 0) ::kill(-group, SIGKILL);
  }
  for (int i = 0; i < 3; ++i)
    if (kForwarded[i] == signal && previous[i].sa_handler != SIG_DFL && previous[i].sa_handler != SIG_IGN) {
      previous[i].sa_handler(signal);
      return;
    }
  std::signal(signal, SIG_DFL);
  ::raise(signal);
}

void forwardSignals() {
  static const bool installed = [] {
    struct sigaction action {};
    action.sa_handler = killGroupsThenChain;
    sigemptyset(&action.sa_mask);
    for (int i = 0; i < 3; ++i) sigaction(kForwarded[i], &action, &previous[i]);
    return true;
  }();
  (void)installed;
}

// One program's slot, from before it is started until it has ended. The forwarded signals are
// blocked on the starting thread until the group is in the slot: a handler running there would
// wait for itself. With more programs than slots, the rest are killed only by their timeouts.
class RunningGroup {
 public:
  RunningGroup() {
    sigset_t forwarded;
    sigemptyset(&forwarded);
    for (int signal : kForwarded) sigaddset(&forwarded, signal);
    pthread_sigmask(SIG_BLOCK, &forwarded, &unblocked_);
    for (std::atomic<pid_t>& s : runningGroups) {
      pid_t expected = 0;
      if (s.compare_exchange_strong(expected, kStarting)) {
        slot_ = &s;
        break;
      }
    }
  }
  // The program started as `group` (0: it did not start); a signal blocked meanwhile is handled
  // now, with the group in its slot.
  void started(pid_t group) {
    if (slot_) slot_->store(group);
    if (blocked_) pthread_sigmask(SIG_SETMASK, &unblocked_, nullptr), blocked_ = false;
  }
  ~RunningGroup() { started(0); }
  RunningGroup(const RunningGroup&) = delete;
  RunningGroup& operator=(const RunningGroup&) = delete;

 private:
  std::atomic<pid_t>* slot_ = nullptr;
  sigset_t unblocked_;
  bool blocked_ = true;
};

std::vector<std::string> environment(const std::map<std::string, std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('='));
    if (!extra.count(name)) env.push_back(entry);
  }
  for (const auto& [name, value] : extra) env.push_back(name + "=" + value);
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (std::string& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

}  // namespace

ProcessResult runProcess(const ProcessSpec& spec) {
  if (spec.argv.empty()) throw std::runtime_error("no command to run");
  std::vector<std::string> argv = spec.argv, env = environment(spec.env);
  std::vector<char*> argp = pointers(argv), envp = pointers(env);

  SpawnSetup s;
  // A process group of its own (POSIX_SPAWN_SETPGROUP with pgroup 0), so that a timeout kills
  // whatever it started too; default signal handling, whatever valo's.
  posix_spawnattr_setflags(&s.attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  posix_spawnattr_setpgroup(&s.attr, 0);
  sigset_t all, none;
  sigfillset(&all);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&s.attr, &all);
  posix_spawnattr_setsigmask(&s.attr, &none);
  const int flags = O_WRONLY | O_CREAT | O_TRUNC;  // not O_CLOEXEC: the program inherits them
  posix_spawn_file_actions_addopen(&s.actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&s.actions, STDOUT_FILENO, spec.stdoutFile.c_str(), flags, 0644);
  posix_spawn_file_actions_addopen(&s.actions, STDERR_FILENO, spec.stderrFile.c_str(), flags, 0644);
  // glibc 2.29's chdir action: the child changes directory before exec.
  posix_spawn_file_actions_addchdir_np(&s.actions, spec.workingDirectory.c_str());

  const auto start = std::chrono::steady_clock::now();
  forwardSignals();
  RunningGroup running;
  pid_t pid = 0;
  if (const int err = posix_spawnp(&pid, argp[0], &s.actions, &s.attr, argp.data(), envp.data()); err != 0)
    throw std::runtime_error(fmt::format("cannot start {}: {}", spec.argv[0], std::strerror(err)));
  running.started(pid);  // its process group's id is its pid (setpgroup 0)

  ProcessResult result;
  const auto deadline = start + std::chrono::duration<double>(spec.timeoutSeconds);
  int status = 0;
  auto pause = std::chrono::microseconds(200);
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) throw std::runtime_error(fmt::format("waitpid: {}", std::strerror(errno)));
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(-pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      result.timedOut = true;
      break;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(20000));
  }
  // What it left running in its group goes with it.
  ::kill(-pid, SIGKILL);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status) && !result.timedOut) result.exitCode = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

std::string fileTail(const std::filesystem::path& file, int maxLines, std::size_t maxBytes) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - std::streamoff(maxBytes));
  in.seekg(from);
  std::string text(std::size_t(size - from), '\0');
  in.read(text.data(), std::streamsize(text.size()));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::size_t begin = text.size();
  for (int lines = 0; begin > 0; --begin)
    if (text[begin - 1] == '\n' && ++lines == maxLines) break;
  return text.substr(begin);
}

std::string shellQuoted(const std::vector<std::string>& argv) {
  std::string out;
  for (const std::string& a : argv) {
    if (!out.empty()) out += ' ';
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789-_./=:,+@%") == std::string::npos;
    if (plain) {
      out += a;
      continue;
    }
    out += '\'';
    for (char ch : a) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    out += '\'';
  }
  return out;
}

}  // namespace valo::suite
