#pragma once
/// \file quiet_messages.h
/// Raises the trace level of OpenCASCADE's default messenger's printers while alive, so that
/// its reports (the STEP writer's transfer statistics, the STEP parser's syntax errors) do not
/// land on the caller's stdout; the bridge reports what matters in its own one-line messages.
#include <Message.hxx>
#include <Message_Gravity.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>

#include <utility>
#include <vector>

namespace sv::occ::detail {

class QuietMessages {
 public:
  /// Printers keep only messages of gravity `keep` and above (Message_Alarm: none but alarms).
  explicit QuietMessages(Message_Gravity keep = Message_Fail) {
    const Message_SequenceOfPrinters& printers = Message::DefaultMessenger()->Printers();
    for (Message_SequenceOfPrinters::Iterator it(printers); it.More(); it.Next()) {
      saved_.emplace_back(it.Value(), it.Value()->GetTraceLevel());
      it.Value()->SetTraceLevel(keep);
    }
  }
  ~QuietMessages() {
    for (auto& [printer, level] : saved_) printer->SetTraceLevel(level);
  }
  QuietMessages(const QuietMessages&) = delete;
  QuietMessages& operator=(const QuietMessages&) = delete;

 private:
  std::vector<std::pair<Handle(Message_Printer), Message_Gravity>> saved_;
};

}  // namespace sv::occ::detail
