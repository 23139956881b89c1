#pragma once
/// \file occt_signals.h
/// While an OcctSignalScope is alive, OpenCASCADE's own signal handlers (OSD::SetSignal) turn
/// a crash inside OpenCASCADE (SIGSEGV, SIGBUS, SIGFPE, SIGILL: e.g. a null handle its STEP
/// translator dereferences on a malformed file, found by fuzz_step_read) into a
/// Standard_Failure, which detail::guarded catches (OCC_CATCH_SIGNALS; the bridge is compiled
/// with OCC_CONVERT_SIGNALS, as OpenCASCADE itself is). The handlers that were there before
/// (the application's, a sanitizer's) are put back afterwards, so nothing outside the bridge
/// sees them. SIGINT keeps the application's handler throughout (a command's Ctrl-C handler,
/// Python's): OpenCASCADE's would swallow it. Scopes on several threads at once (two reads in
/// parallel) share one installation: the first in installs, the last out restores (the
/// process's signal actions are one resource; its count is guarded by a mutex). The alternate
/// stack is per thread, per scope.
#include <OSD.hxx>

#include <csignal>
#include <mutex>

namespace sv::occ::detail {

/// A signal turned into an exception leaves by longjmp from its handler, with the signal still
/// blocked (setjmp keeps no signal mask): unblock them, or the next crash would kill the process.
inline void unblockCrashSignals() {
  sigset_t set;
  sigemptyset(&set);
  for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL}) sigaddset(&set, s);
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
}

class OcctSignalScope {
 public:
  OcctSignalScope() {
    {
      Shared& shared = sharedState();
      const std::lock_guard<std::mutex> lock(shared.mutex);
      if (shared.scopes++ == 0) {
        for (int i = 0; i < kCount; ++i) sigaction(kSignals[i], nullptr, &shared.saved[i]);
        OSD::SetSignal(OSD_SignalMode_Set, false);
        for (int i = 0; i < kCount; ++i)
          if (kSignals[i] == SIGINT) sigaction(SIGINT, &shared.saved[i], nullptr);  // the application's Ctrl-C
      }
    }
    // SIGSEGV on an alternate stack: a stack overflow (OpenCASCADE recursing along a
    // reference cycle it does not detect) then reaches the handler too.
    altStack_.ss_sp = altMemory_;
    altStack_.ss_size = sizeof altMemory_;
    altStack_.ss_flags = 0;
    if (sigaltstack(&altStack_, &savedAltStack_) == 0) {
      struct sigaction segv;
      if (sigaction(SIGSEGV, nullptr, &segv) == 0) {
        segv.sa_flags |= SA_ONSTACK;
        sigaction(SIGSEGV, &segv, nullptr);
      }
    }
  }
  ~OcctSignalScope() {
    unblockCrashSignals();
    sigaltstack(&savedAltStack_, nullptr);
    Shared& shared = sharedState();
    const std::lock_guard<std::mutex> lock(shared.mutex);
    if (--shared.scopes == 0)
      for (int i = 0; i < kCount; ++i) sigaction(kSignals[i], &shared.saved[i], nullptr);
  }
  OcctSignalScope(const OcctSignalScope&) = delete;
  OcctSignalScope& operator=(const OcctSignalScope&) = delete;

 private:
  /// Every signal OSD::SetSignal may take over on Linux.
  static constexpr int kSignals[] = {SIGHUP, SIGINT, SIGQUIT, SIGILL, SIGTRAP, SIGABRT, SIGBUS, SIGFPE,
                                     SIGSEGV, SIGSYS, SIGXCPU, SIGXFSZ, SIGTERM, SIGPIPE, SIGALRM};
  static constexpr int kCount = sizeof kSignals / sizeof kSignals[0];
  /// The handlers before the first scope, and how many scopes are alive.
  struct Shared {
    std::mutex mutex;
    int scopes = 0;
    struct sigaction saved[kCount];
  };
  static Shared& sharedState() {
    static Shared shared;
    return shared;
  }
  stack_t altStack_{}, savedAltStack_{};
  alignas(16) char altMemory_[1 << 16];
};

}  // namespace sv::occ::detail
