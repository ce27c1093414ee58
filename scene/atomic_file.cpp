#include "scene/atomic_file.hpp"

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <string>

#include <fmt/format.h>
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include "scene/error.hpp"

namespace valo::scene {
namespace {

// The temporaries being written, where a signal handler can read them: fixed slots of plain
// characters (no allocation, no locks; only async-signal-safe calls in the handler). A slot is
// claimed (Writing), filled, then published (Live); the handler unlinks only Live ones. With
// more writes in flight than slots, the rest are left to the next run's sweep.
enum SlotState : int { kFree, kWriting, kLive };
struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
std::array<Slot, 64> slots;

class Registered {
 public:
  explicit Registered(const std::filesystem::path& file) {
    const std::string& text = file.native();
    if (text.size() >= PATH_MAX) return;
    for (Slot& s : slots) {
      int expected = kFree;
      if (!s.state.compare_exchange_strong(expected, kWriting)) continue;
      std::memcpy(s.path, text.c_str(), text.size() + 1);
      s.state.store(kLive);
      slot_ = &s;
      return;
    }
  }
  ~Registered() {
    if (slot_) slot_->state.store(kFree);
  }
  Registered(const Registered&) = delete;
  Registered& operator=(const Registered&) = delete;

 private:
  Slot* slot_ = nullptr;
};

extern "C" void removeTemporariesAndExit(int signal) {
  for (Slot& s : slots)
    if (s.state.load() == kLive) unlink(s.path);
  std::signal(signal, SIG_DFL);
  raise(signal);
}

// The PID in ".STEM.tmp-PID-N.EXT", or 0 when `name` is not a temporary's.
pid_t temporaryOwner(const std::string& name) {
  if (name.empty() || name.front() != '.') return 0;
  const auto at = name.rfind(".tmp-");
  if (at == std::string::npos) return 0;
  long pid = 0;
  std::size_t i = at + 5;
  for (; i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])); ++i) pid = pid * 10 + (name[i] - '0');
  if (i == at + 5 || i >= name.size() || name[i] != '-' || pid <= 0 || pid > INT_MAX) return 0;
  return static_cast<pid_t>(pid);
}

// Each folder is swept once per process, on its first write.
void sweepOnce(const std::filesystem::path& folder) {
  static std::mutex mutex;
  static std::set<std::filesystem::path> swept;
  std::error_code ec;
  const std::filesystem::path key = std::filesystem::weakly_canonical(folder, ec);
  {
    std::lock_guard lock(mutex);
    if (!swept.insert(ec ? folder : key).second) return;
  }
  removeStaleTemporaries(folder);
}

}  // namespace

std::size_t removeStaleTemporaries(const std::filesystem::path& folder) {
  std::size_t removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t owner = temporaryOwner(it->path().filename().string());
    // kill(pid, 0) fails with ESRCH only when no such process exists; a live one (or one we may
    // not signal: EPERM) keeps its files.
    if (owner == 0 || owner == getpid() || kill(owner, 0) == 0 || errno != ESRCH) continue;
    std::error_code removeError;
    if (it->is_regular_file(removeError) && std::filesystem::remove(it->path(), removeError)) ++removed;
  }
  return removed;
}

void removeTemporariesOnSignal() {
  struct sigaction action {};
  action.sa_handler = removeTemporariesAndExit;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);
}

void writeAtomically(const std::filesystem::path& destination,
                     const std::function<void(const std::filesystem::path&)>& write) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path folder = destination.parent_path().empty() ? "." : destination.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw InputError(fmt::format("{}: cannot write: {} {}", destination.string(), folder.string(),
                                 std::filesystem::exists(folder, ec) ? "is not a folder" : "does not exist"));
  sweepOnce(folder);
  // ".name.tmp-PID-N.ext": hidden, unique per process and call, and with the extension kept so
  // writers that choose the format by extension still work.
  const std::filesystem::path temporary = folder / fmt::format(".{}.tmp-{}-{}{}", destination.stem().string(), getpid(),
                                                               counter++, destination.extension().string());
  const Registered registered(temporary);
  try {
    write(temporary);
    std::filesystem::rename(temporary, destination);
  } catch (...) {
    std::filesystem::remove(temporary, ec);
    throw;
  }
}

void writeTextAtomically(const std::filesystem::path& destination, std::string_view text) {
  writeAtomically(destination, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw InputError(fmt::format("{}: cannot write", destination.string()));
  });
}

}  // namespace valo::scene
