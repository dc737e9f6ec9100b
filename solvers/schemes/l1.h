#ifndef FRODE_SOLVERS_SCHEMES_L1_H_
#define FRODE_SOLVERS_SCHEMES_L1_H_

#include <memory>

#include "frode/solvers/scheme.h"

namespace frode {

// The L1 discretisation of the Caputo derivative, 0 < alpha <= 1, implicit:
//
//   D^a y(t_n) ~ sum_{j=1}^{n} d_{n,j} (y_j - y_{j-1}),
//   d_{n,j} = [(t_n - t_{j-1})^{1-a} - (t_n - t_j)^{1-a}] / (tau_j Gamma(2-a)),
//
// on any mesh: uniform, graded t_n = T (n/N)^r (M. Stynes, E. O'Riordan, J. L. Gracia,
// "Error analysis of a finite difference method on graded meshes for a time-fractional
// diffusion equation", SIAM J. Numer. Anal. 55(2), 2017, 1057-1079), given points
// (SolverOptions::mesh), or the mesh an adaptive solve grows (SolverOptions::adaptive)
// under the error estimate L1LocalErrorEstimator (adaptive/local_error.h). The history sum
// runs over the increments y_j - y_{j-1}; in an adaptive solve an increment enters it only
// when its step is accepted.
//
// Order: 2 - a for smooth solutions. For solutions with a t^a term the global error is
// O(N^{-min(r a, 2 - a)}) (Stynes et al., Thm. 5.2), so r = (2 - a)/a restores 2 - a; at a
// fixed t away from 0 the uniform mesh already gives O(N^{-1}) (Gracia, O'Riordan,
// Stynes, Comput. Methods Appl. Math. 18, 2018).
std::unique_ptr<Scheme> CreateL1Scheme();

}  // namespace frode

#endif  // FRODE_SOLVERS_SCHEMES_L1_H_
