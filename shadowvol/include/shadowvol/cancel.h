#pragma once
/// \file cancel.h
/// Cancellation and progress, carried in every long call's Options (no process-wide state):
/// a CancelToken the caller owns — cancelled by a signal handler, a button, Python's
/// KeyboardInterrupt, or by a deadline set on it — that the algorithms poll between units of
/// work (faces, patches, contours, pixels' rows); and a progress callback (stage, done, total).
/// Work that sees the token stopped ends at its next check and returns what is finished, its
/// result saying so (e.g. FaceSilhouettes::cancelled, AccessResult::Status::Cancelled).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

namespace sv {

/// Why a token stopped.
enum class StopReason {
  None,       ///< not stopped
  Cancelled,  ///< cancel() was called (on it or on its parent)
  TimedOut    ///< its (or its parent's) deadline passed
};
inline const char* toString(StopReason r) {
  return r == StopReason::Cancelled ? "cancelled" : r == StopReason::TimedOut ? "timed out" : "none";
}

/// A cancellation flag with an optional deadline and an optional parent whose stop it follows.
/// cancel() is a lock-free atomic store: async-signal-safe (a SIGINT handler may call it).
/// Thread-safe: any thread may poll while another cancels.
class CancelToken {
 public:
  using Clock = std::chrono::steady_clock;

  CancelToken() = default;
  /// A token that also stops when `parent` does (e.g. a command's --timeout under the caller's
  /// Ctrl-C token). The parent must outlive it.
  explicit CancelToken(const CancelToken* parent) : parent_(parent) {}
  CancelToken(const CancelToken&) = delete;
  CancelToken& operator=(const CancelToken&) = delete;

  /// Ask the work to stop at its next check.
  void cancel() noexcept { cancelled_.store(true, std::memory_order_relaxed); }
  /// Stop once `t` is reached (replaces an earlier deadline).
  void setDeadline(Clock::time_point t) noexcept { deadline_.store(t.time_since_epoch().count(), std::memory_order_relaxed); }
  /// Stop `seconds` from now; seconds <= 0 removes the deadline.
  void setTimeout(double seconds) noexcept {
    if (seconds <= 0) {
      deadline_.store(kNever, std::memory_order_relaxed);
      return;
    }
    setDeadline(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)));
  }

  /// cancel() was called on this token or on a parent.
  bool cancelRequested() const noexcept {
    return cancelled_.load(std::memory_order_relaxed) || (parent_ != nullptr && parent_->cancelRequested());
  }
  /// This token's own deadline (not a parent's) has passed.
  bool deadlinePassed() const noexcept {
    const auto d = deadline_.load(std::memory_order_relaxed);
    return d != kNever && Clock::now().time_since_epoch().count() >= d;
  }
  /// Cancelled, or a deadline (own or a parent's) passed: the check the algorithms make.
  bool stopped() const noexcept { return reason() != StopReason::None; }
  /// Why it stopped: a cancel (own or parent's) first, then a deadline.
  StopReason reason() const noexcept {
    if (cancelRequested()) return StopReason::Cancelled;
    for (const CancelToken* t = this; t != nullptr; t = t->parent_)
      if (t->deadlinePassed()) return StopReason::TimedOut;
    return StopReason::None;
  }

 private:
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  std::atomic<bool> cancelled_{false};
  std::atomic<std::int64_t> deadline_{kNever};  ///< Clock ticks since its epoch, or kNever
  const CancelToken* parent_ = nullptr;
};

/// True when `token` is given and stopped.
inline bool stopRequested(const CancelToken* token) { return token != nullptr && token->stopped(); }

/// Progress of a long call: (stage, units done, units in the stage). Called from worker
/// threads, serialised by the callee; stages and counts arrive in order. May be empty.
using ProgressFn = std::function<void(const std::string& stage, int done, int total)>;

}  // namespace sv
