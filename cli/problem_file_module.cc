// The problem-files module (libfrode_cli_problem_files.so, cli/cli_modules.h): hands the
// GiNaC-based loader to `--problem-file`, so that the frode executable itself does not
// load GiNaC and CLN for the runs that solve a catalog problem.
#include "frode/cli/cli_modules.h"
#include "frode/problems/problem_file.h"

namespace {

const bool frode_problem_file_loader_registered =
    ::frode::cli::RegisterProblemFileLoader(&::frode::LoadProblemFile);

}  // namespace
