// The entry point of the `frode` executable. Everything else of the command is in the
// object library frode_cli_commands, which the Python module links too (docs/python.md).
#include "frode/cli/command.h"
#include "frode/cli/process_heap.h"

int main(int argc, char** argv) {
  // The process is the executable's own: its malloc may be set up for the solve's arrays
  // (a library linked into someone else's program does not do this).
  frode::cli::UseHugePageHeap();
  return frode::cli::RunMain(argc, argv);
}
