#pragma once
/// \file occt_signals.h
/// While an OcctSignalScope is alive, OpenCASCADE's own signal handlers (OSD::SetSignal) turn
/// a crash inside OpenCASCADE (SIGSEGV, SIGBUS, SIGFPE, SIGILL: e.g. a null handle its STEP
/// translator dereferences on a malformed file, found by fuzz_step_read) into a
/// Standard_Failure, which detail::guarded catches (OCC_CATCH_SIGNALS; the bridge is compiled
/// with OCC_CONVERT_SIGNALS, as OpenCASCADE itself is). The handlers that were there before
/// (the application's, a sanitizer's) are put back afterwards, so nothing outside the bridge
/// sees them. Not thread-safe: one scope at a time, on the thread that reads.
#include <OSD.hxx>

#include <csignal>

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
    for (int i = 0; i < kCount; ++i) sigaction(kSignals[i], nullptr, &saved_[i]);
    OSD::SetSignal(OSD_SignalMode_Set, false);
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
    for (int i = 0; i < kCount; ++i) sigaction(kSignals[i], &saved_[i], nullptr);
    sigaltstack(&savedAltStack_, nullptr);
  }
  OcctSignalScope(const OcctSignalScope&) = delete;
  OcctSignalScope& operator=(const OcctSignalScope&) = delete;

 private:
  /// Every signal OSD::SetSignal may take over on Linux.
  static constexpr int kSignals[] = {SIGHUP, SIGINT, SIGQUIT, SIGILL, SIGTRAP, SIGABRT, SIGBUS, SIGFPE,
                                     SIGSEGV, SIGSYS, SIGXCPU, SIGXFSZ, SIGTERM, SIGPIPE, SIGALRM};
  static constexpr int kCount = sizeof kSignals / sizeof kSignals[0];
  struct sigaction saved_[kCount];
  stack_t altStack_{}, savedAltStack_{};
  alignas(16) char altMemory_[1 << 16];
};

}  // namespace sv::occ::detail
