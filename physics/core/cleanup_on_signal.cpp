#include "physics/core/cleanup_on_signal.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>


namespace telenano::core {

namespace {

constexpr int kSlots = 32;
constexpr std::size_t kPathBytes = 4096;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
constexpr int kSignalCount = int(sizeof kSignals / sizeof kSignals[0]);

std::atomic<pid_t> g_groups[kSlots];

struct PathSlot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 armed
  unsigned order = 0;
  char path[kPathBytes] = {};
};
PathSlot g_paths[kSlots];
std::atomic<unsigned> g_order{0};

struct sigaction g_previous[kSignalCount];
std::once_flag g_installed;

void on_signal(int sig) {
  const int saved_errno = errno;
  for (auto& g : g_groups)
    if (const pid_t pgid = g.load(std::memory_order_acquire); pgid > 0) ::kill(-pgid, SIGKILL);
  // Newest first: the files inside a folder were registered after it.
  bool done[kSlots] = {};
  for (;;) {
    int best = -1;
    for (int i = 0; i < kSlots; ++i)
      if (!done[i] && g_paths[i].state.load(std::memory_order_acquire) == 2 &&
          (best < 0 || g_paths[i].order > g_paths[best].order))
        best = i;
    if (best < 0) break;
    done[best] = true;
    if (::unlink(g_paths[best].path) != 0) ::rmdir(g_paths[best].path);
  }
  int which = 0;
  while (which < kSignalCount && kSignals[which] != sig) ++which;
  const struct sigaction& old = g_previous[which < kSignalCount ? which : 0];
  errno = saved_errno;
  if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN) return;
  if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler != SIG_DFL) {
    old.sa_handler(sig);
    return;
  }
  if ((old.sa_flags & SA_SIGINFO) && old.sa_sigaction) {
    old.sa_sigaction(sig, nullptr, nullptr);
    return;
  }
  // The default action: end with this signal, as if we had not been here.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  ::sigaction(sig, &dfl, nullptr);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::sigprocmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(sig);
}

void install_once() {
  std::call_once(g_installed, [] {
    for (int i = 0; i < kSignalCount; ++i) {
      struct sigaction sa {};
      sa.sa_handler = on_signal;
      sigemptyset(&sa.sa_mask);
      for (int s : kSignals) sigaddset(&sa.sa_mask, s);  // one clean-up at a time
      sa.sa_flags = SA_RESTART;
      ::sigaction(kSignals[i], &sa, &g_previous[i]);
    }
  });
}

}  // namespace

ScopedProcessGroup::ScopedProcessGroup(pid_t pgid) : slot_(-1) {
  install_once();
  for (int i = 0; i < kSlots && slot_ < 0; ++i) {
    pid_t expected = 0;
    if (g_groups[i].compare_exchange_strong(expected, pgid, std::memory_order_acq_rel)) slot_ = i;
  }
  // No slot (32 helpers at once): it still gets killed on every normal path.
}

ScopedProcessGroup::~ScopedProcessGroup() {
  if (slot_ >= 0) g_groups[slot_].store(0, std::memory_order_release);
}

ScopedRemoval::ScopedRemoval(const std::string& path) : slot_(-1) {
  if (path.size() >= kPathBytes) return;
  install_once();
  for (int i = 0; i < kSlots && slot_ < 0; ++i) {
    int expected = 0;
    if (g_paths[i].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) slot_ = i;
  }
  if (slot_ < 0) return;
  std::memcpy(g_paths[slot_].path, path.c_str(), path.size() + 1);
  g_paths[slot_].order = g_order.fetch_add(1, std::memory_order_relaxed);
  g_paths[slot_].state.store(2, std::memory_order_release);
}

ScopedRemoval::~ScopedRemoval() {
  if (slot_ >= 0) g_paths[slot_].state.store(0, std::memory_order_release);
}

}  // namespace telenano::core
