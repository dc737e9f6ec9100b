#ifndef FRODE_SOLVERS_FIXED_MESH_H_
#define FRODE_SOLVERS_FIXED_MESH_H_

// Internal: the mesh frode::Solve steps on when options.adaptive is off, for the code that
// needs it before the solve (the grid error of `frode solve`, cli/grid_error.h).

#include <cstddef>

#include "frode/solvers/mesh.h"
#include "frode/solvers/options.h"
#include "frode/solvers/problem.h"

namespace frode {

// options.mesh's points, else the uniform (mesh_grading 1) or graded mesh of num_steps
// steps on [problem.t0, problem.T]. Throws as the Mesh factories do for options that Solve
// refuses.
Mesh FixedMesh(const Problem& problem, const SolverOptions& options, std::size_t num_steps);

}  // namespace frode

#endif  // FRODE_SOLVERS_FIXED_MESH_H_
