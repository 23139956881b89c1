// sv_make_samples OUTDIR: write the sample STEP files and scene presets into OUTDIR.

#include "sv_samples/sample_set.h"

#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>

#include <iostream>
#include <string>

#include <sys/stat.h>

#ifdef __linux__
#include <sys/personality.h>
#include <unistd.h>
#endif

namespace {

/// Run this program again, once, with address-space randomisation off. OCCT 7.6's STEP colour
/// writer emits the presentation entities (STYLED_ITEM chains) of a multi-object file in the
/// order of a map hashed on shape pointers, so with random addresses the tail of the file is
/// permuted from run to run; with fixed addresses the same build writes the same bytes. Any
/// failure leaves the process as it is (the geometry is the same either way). For the same reason
/// nothing of a size that depends on the arguments is allocated before the shapes are built
/// (see main): the heap layout, and so the pointers, must not depend on the output path.
void reexecWithFixedAddresses(char** argv) {
#ifdef __linux__
  const int current = personality(0xffffffff);
  if (current == -1 || (current & ADDR_NO_RANDOMIZE) != 0) return;
  if (personality(static_cast<unsigned long>(current) | ADDR_NO_RANDOMIZE) == -1) return;
  execv("/proc/self/exe", argv);  // returns only on failure
#else
  (void)argv;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  reexecWithFixedAddresses(argv);
  if (argc != 2) {
    std::cerr << "usage: sv_make_samples OUTDIR\n"
                 "  writes pawn, torus_sphere, teapot_mug, part_undercut, part_draft (.step + .scene)\n";
    return 2;
  }
  struct stat info {};
  if (stat(argv[1], &info) != 0 || !S_ISDIR(info.st_mode)) {
    std::cerr << "sv_make_samples: output folder '" << argv[1] << "' does not exist\n";
    return 1;
  }
  // Fixed-size buffer for the path, whatever its length (see reexecWithFixedAddresses)
  std::string outDir;
  outDir.reserve(4096);
  outDir = argv[1];
  // Keep OCCT's transfer statistics off the terminal; failures still come back as messages
  for (Message_SequenceOfPrinters::Iterator it(Message::DefaultMessenger()->Printers()); it.More(); it.Next()) {
    it.Value()->SetTraceLevel(Message_Fail);
  }
  const sv::samples::WriteResult result = sv::samples::writeSampleSet(outDir);
  for (const std::string& f : result.files) std::cout << "wrote " << f << "\n";
  if (!result.ok) {
    std::cerr << "sv_make_samples: " << result.message << "\n";
    return 1;
  }
  return 0;
}
