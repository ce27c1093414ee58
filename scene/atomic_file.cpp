#include "scene/atomic_file.hpp"

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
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

// This machine's name as temporaries carry it: letters, digits and '_' of gethostname's, so that
// a folder many machines write into (a reference cache on NFS) tells their temporaries apart.
const std::string& hostTag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (gethostname(name, sizeof name - 1) != 0) return std::string("host");
    std::string t;
    for (const char* c = name; *c && t.size() < 40; ++c)
      if (std::isalnum(static_cast<unsigned char>(*c)) || *c == '_') t += *c;
    return t.empty() ? std::string("host") : t;
  }();
  return tag;
}

// The writer of ".STEM.tmp-PID.HOST-N.EXT" (or, as earlier valo wrote, ".STEM.tmp-PID-N.EXT",
// taken for this machine's): pid 0 when `name` is not a temporary's.
struct Owner {
  pid_t pid = 0;
  std::string host;
};

Owner temporaryOwner(const std::string& name) {
  if (name.empty() || name.front() != '.') return {};
  const auto at = name.rfind(".tmp-");
  if (at == std::string::npos) return {};
  long pid = 0;
  std::size_t i = at + 5;
  for (; i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])); ++i) pid = pid * 10 + (name[i] - '0');
  if (i == at + 5 || i >= name.size() || pid <= 0 || pid > INT_MAX) return {};
  std::string host = hostTag();
  if (name[i] == '.') {
    const auto dash = name.find('-', i + 1);
    if (dash == std::string::npos) return {};
    host = name.substr(i + 1, dash - i - 1);
    i = dash;
  }
  if (name[i] != '-') return {};
  return {static_cast<pid_t>(pid), host};
}

// Another machine's temporary cannot be asked about its process: it is stale after a day.
constexpr auto kForeignTemporaryAge = std::chrono::hours(24);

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
    const Owner owner = temporaryOwner(it->path().filename().string());
    if (owner.pid == 0) continue;
    if (owner.host != hostTag()) {
      std::error_code timeError;
      const auto written = std::filesystem::last_write_time(it->path(), timeError);
      if (timeError || std::filesystem::file_time_type::clock::now() - written < kForeignTemporaryAge) continue;
    } else if (owner.pid == getpid() || kill(owner.pid, 0) == 0 || errno != ESRCH) {
      // kill(pid, 0) fails with ESRCH only when no such process exists; a live one (or one we
      // may not signal: EPERM) keeps its files.
      continue;
    }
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
  // ".name.tmp-PID.HOST-N.ext": hidden, unique per machine, process and call, and with the
  // extension kept so writers that choose the format by extension still work.
  const std::filesystem::path temporary =
      folder / fmt::format(".{}.tmp-{}.{}-{}{}", destination.stem().string(), getpid(), hostTag(), counter++,
                           destination.extension().string());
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
