#pragma once
/// \file occt_guard.h
/// The bridge's single way of calling OpenCASCADE: every call path runs inside
/// try { OCC_CATCH_SIGNALS … } catch (const Standard_Failure&), so no OpenCASCADE exception
/// (nor a signal, where OCCT converts them) crosses the bridge's public API.
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>

#include "occt_signals.h"

#include <exception>
#include <new>
#include <string>

namespace sv::occ::detail {

/// Describe an OpenCASCADE failure in one line: its type and message.
inline std::string describe(const Standard_Failure& e) {
  std::string what = e.DynamicType()->Name();
  const char* msg = e.GetMessageString();
  if (msg != nullptr && *msg != '\0') what += std::string(": ") + msg;
  for (char& c : what)
    if (c == '\n' || c == '\r') c = ' ';
  return what;
}

/// Run f(); return true on success, false with error set to a one-line description when f
/// throws (Standard_Failure, std::bad_alloc or any std::exception).
template <class F>
bool guarded(F&& f, std::string& error) {
  try {
    OCC_CATCH_SIGNALS
    f();
    return true;
  } catch (const Standard_Failure& e) {
    unblockCrashSignals();  // in case it was a signal (occt_signals.h)
    error = describe(e);
  } catch (const std::bad_alloc&) {
    error = "out of memory";
  } catch (const std::exception& e) {
    error = e.what();
  }
  return false;
}

}  // namespace sv::occ::detail
