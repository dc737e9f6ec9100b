"""frode.solve: multi-order Caputo initial-value problems with a Python right-hand side."""

import inspect
import warnings

import numpy as np

from . import _frode

_DEFAULTS = _frode._solver_defaults

Solution = _frode.Solution


class SolverWarning(UserWarning):
    """A doubt about a solve that still succeeded (Solution.warnings), e.g. the stability
    probe's finding that the scheme amplifies a stiff mode at this step size."""


class CallbackError(RuntimeError):
    """A callback (f, jac or observer) raised an exception inside frode.solve.

    The solve ended with status 'callback_failed' at the step that called it; the
    exception is raised again after the solve, chained as __cause__ (so the traceback
    shows where f failed), with:

      solution  the partial Solution: every step computed before the failing one
      step      that step n (Solution.failed_step)
      t         its time t_n (Solution.failed_time)

    str(error) is frode's message, e.g.
    "step 9 (t = 0.5625): f threw at t = 0.5: ValueError: boom".
    KeyboardInterrupt and other BaseExceptions that are not Exceptions are raised as they
    are, not wrapped.
    """

    def __init__(self, message, solution):
        super().__init__(message)
        self.solution = solution
        self.step = solution.failed_step
        self.t = solution.failed_time


def _takes_out_argument(func, plain):
    """Whether func has plain + 1 required positional parameters: func(t, y, out)."""
    bound = inspect.ismethod(func)
    code_owner = func.__func__ if bound else func
    if inspect.isfunction(code_owner):  # the common case, without inspect.signature's ~20 us
        code = code_owner.__code__
        required = code.co_argcount - len(code_owner.__defaults__ or ()) - bound
        return required == plain + 1
    try:
        parameters = inspect.signature(func).parameters.values()
    except (TypeError, ValueError):  # builtins without a signature: the return style
        return False
    positional = [p for p in parameters
                  if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    required = [p for p in positional if p.default is p.empty]
    return len(required) == plain + 1


def _vector(name, value, d=None):
    """value as a 1-D float64 array; a scalar becomes d copies when d is given."""
    a = np.asarray(value, dtype=float)
    if a.ndim == 0 and d is not None:
        a = np.full(d, float(a))
    a = np.atleast_1d(a)
    if a.ndim != 1:
        raise ValueError(f"{name}: expected a number or a 1-D array, got shape {a.shape}")
    if d is not None and a.size != d:
        raise ValueError(f"{name}: {a.size} values for {d} components (y0 has {d})")
    return np.ascontiguousarray(a)


def _tolerance(name, value):
    """rtol / atol as (the scalar, the per-component list): a number applies to every
    component; a 1-D array gives one value per component (SolverOptions::component_*)."""
    a = np.asarray(value, dtype=float)
    if a.ndim == 0:
        return float(a), ()  # the empty tuple is a singleton: nothing allocated per solve
    if a.ndim != 1 or a.size == 0:
        raise ValueError(f"{name}: expected a number or a 1-D array with one value per "
                         f"component, got shape {a.shape}")
    return _DEFAULTS[name], tuple(a.tolist())


def _pattern(jac_sparsity, d):
    """(rows, cols) of the structural nonzeros: from a scipy.sparse matrix (anything with
    .tocoo()), a (rows, cols) pair of index arrays, or a dense d x d array."""
    if jac_sparsity is None:
        return None, None
    if hasattr(jac_sparsity, "tocoo"):
        coo = jac_sparsity.tocoo()
        rows, cols = np.asarray(coo.row), np.asarray(coo.col)
    elif isinstance(jac_sparsity, tuple) and len(jac_sparsity) == 2:
        rows, cols = (np.asarray(v) for v in jac_sparsity)
        if rows.shape != cols.shape or rows.ndim != 1:
            raise ValueError("jac_sparsity: (rows, cols) must be two 1-D index arrays "
                             f"of equal length, got shapes {rows.shape} and {cols.shape}")
    else:
        dense = np.asarray(jac_sparsity)
        if dense.shape != (d, d):
            raise ValueError(f"jac_sparsity: expected a ({d}, {d}) array, got {dense.shape}")
        rows, cols = np.nonzero(dense)
    if rows.size and not np.issubdtype(rows.dtype, np.integer):
        raise TypeError("jac_sparsity: row and column indices must be integers")
    return rows.astype(int).tolist(), cols.astype(int).tolist()


def solve(f=None, alpha=None, y0=None, T=None, h=None, *, scheme=None, history=None,
          jac=None, jac_sparsity=None, dy0=None, t0=0.0, num_steps=None, inplace=None,
          problem=None, problem_file=None, parameters=None,
          mesh_grading=_DEFAULTS["mesh_grading"], mesh=None, adaptive=False,
          rtol=_DEFAULTS["rtol"], atol=_DEFAULTS["atol"], initial_step=_DEFAULTS["initial_step"],
          min_step=_DEFAULTS["min_step"], max_step=_DEFAULTS["max_step"],
          max_steps=_DEFAULTS["max_steps"], nonlinear=_DEFAULTS["nonlinear"],
          newton_jacobian=_DEFAULTS["newton_jacobian"],
          nonlinear_tolerance=_DEFAULTS["nonlinear_tolerance"],
          max_iterations=_DEFAULTS["max_iterations"],
          corrector_iterations=_DEFAULTS["corrector_iterations"],
          soe_tolerance=_DEFAULTS["soe_tolerance"], soe_local_window=_DEFAULTS["soe_local_window"],
          output_every=_DEFAULTS["output_every"], memory_limit=_DEFAULTS["memory_limit"],
          max_work=_DEFAULTS["max_work"], stability_probe=_DEFAULTS["stability_probe"],
          observer=None):
    """Solve D^alpha_i y_i(t) = f_i(t, y(t)), i = 1..d, on [t0, T] (Caputo derivatives).

    Parameters
    ----------
    f : callable
        The right-hand side, in one of two forms (chosen from f's signature, or by
        `inplace`):
          f(t, y) -> array of d values (a list or, for d = 1, a float is fine), or
          f(t, y, out) -> None, writing all d values into `out`.
        y (and out) are float64 arrays of shape (d,) that frode reuses for every call:
        y is read-only, and holds the next call's values afterwards, so copy it if you
        keep it. The out form saves one array allocation and conversion per call (about
        0.3 us of the ~1-2 us a Python call costs); docs/python.md has the measured cost.
        f is never called concurrently within one solve.
    alpha : float or array of d floats
        The orders alpha_i in (0, 2]; a number applies to every component.
    y0 : float or array of d floats
        y(t0). Components with alpha_i > 1 also need y'(t0): `dy0`.
    T : float
        Final time, > t0.
    h : float, optional
        Step size; the mesh has N = (T - t0) / h steps (rounded up unless within 1e-9 of an
        integer), its step is (T - t0) / N. Give h or `num_steps`, or a `mesh`, or
        `adaptive=True`.

    Keyword parameters
    ------------------
    problem, problem_file :
        Instead of f, alpha and y0: a problem given as expressions, solved with no Python
        in the loop (C++ speed; docs/python.md, "Problem files and expressions").
        problem_file is the path of a problem file (docs/problem-files.md); problem is a
        frode.ProblemFile from frode.load_problem, a dict of the file's schema, or its
        YAML text. The file's defaults (scheme, history, h) apply to the keywords not
        given; T overrides the file's final time. parameters={name: value} overrides the
        file's parameters (with problem_file or a dict/text problem).
    scheme : str
        One of frode.schemes: 'abm' (frode's default, explicit predictor-corrector),
        'pi1-explicit', 'pi1-implicit', 'pi2-implicit', 'l1', 'flmm-trapezoid',
        'flmm-newton-gregory', 'flmm-bdf2' (docs/schemes.md: orders, stiff behaviour).
        None: a problem file's default, else 'abm'.
    history : str
        How the memory sums are computed: 'auto' (default: direct below 256 steps, fft
        above, soe when memory or work requires it), 'direct', 'fft', 'soe'.
    jac : callable, optional
        The dense Jacobian df/dy for implicit schemes: jac(t, y) -> (d, d) array, or
        jac(t, y, out) writing into a zeroed (d, d) array (write only the nonzeros).
        Without it Newton uses finite differences.
    jac_sparsity : optional
        Where df_i/dy_j can be nonzero, for a large system without `jac`: a scipy.sparse
        matrix, a (rows, cols) pair of index arrays or a dense (d, d) array of truthy
        entries. Newton then forms a coloured sparse finite-difference Jacobian and
        factors it with KLU. A dependence outside the pattern is silently dropped.
    dy0 : float or array of d floats, optional
        y'(t0) for the components with alpha_i > 1 (default 0 there).
    t0 : float
        Initial time (default 0).
    num_steps : int, optional
        Number of steps N instead of h.
    inplace : bool, optional
        Force the f(t, y, out) form (True) or the returning form (False); default: True
        when f has exactly three required positional parameters. jac's form is always
        chosen from its signature.
    mesh_grading : float
        r >= 1: t_n = t0 + (T - t0)(n/N)^r (only schemes that take non-uniform meshes:
        pi1-explicit, pi1-implicit, pi2-implicit, abm, l1; history 'direct' or 'soe').
    mesh : array of floats, optional
        A mesh of your own, t0 = mesh[0] < mesh[1] < ... < mesh[-1] = T, instead of h,
        num_steps and mesh_grading (the same schemes; docs/adaptive.md).
    adaptive : bool
        Error-controlled step size (docs/adaptive.md): the mesh is built during the solve,
        each step accepted when its local error estimate e satisfies
        |e_i| <= atol_i + rtol_i |y_i|. Schemes 'pi2-implicit', 'pi1-implicit',
        'pi1-explicit', 'abm', 'l1'; history 'direct', 'soe' or 'auto' (soe unless
        max_steps < 256); no h, num_steps, mesh_grading or mesh. Solution.stats has accepted_steps and rejected_steps; a step that would have
        to be smaller than the floor ends the solve with status 'step_size_too_small'
        (t and h in the message, the points before kept).
    rtol, atol : float or array of d floats
        adaptive: relative (>= 1e-14) and absolute (> 0) tolerances, one for every
        component or one per component (default 1e-6 and 1e-9).
    initial_step, min_step, max_step : float
        adaptive: the first step (0: chosen from f at t0 to resolve the t^alpha layer),
        the step floor (0: only the rounding floor) and the largest step
        (0: (T - t0) / 10).
    max_steps : int
        adaptive: the most accepted steps (default 100000); reaching it before T is
        'step_size_too_small'.
    nonlinear : str
        Implicit steps: 'newton' (default: frode's modified Newton on KLU for sparse
        Jacobians, KINSOL otherwise), 'kinsol' (KINSOL for every Jacobian) or
        'fixed-point'.
    newton_jacobian : str
        'auto' (default: jac if given, else sparse differences on jac_sparsity, else
        dense differences), 'dense', 'sparse', 'fd'.
    nonlinear_tolerance : float
        Newton stops when max_i |F_i(y)| <= this (absolute on y; default 1e-12).
    max_iterations : int
        Nonlinear iterations per implicit step (default 50).
    corrector_iterations : int
        ABM corrector applications per step (default 1: PECE).
    soe_tolerance, soe_local_window :
        history='soe': relative error of the exponential sum, and the number of newest
        entries summed exactly.
    output_every : int
        Keep every k-th point (and the last) in the Solution.
    memory_limit : int
        Refuse the solve when its estimated memory exceeds this many bytes (0: what the
        machine has available).
    max_work : float
        Refuse the solve when its estimated work exceeds this many multiply-adds
        (default 1e13, about 1.5 h; 0: no ceiling).
    stability_probe : bool
        Probe the scheme on the stiffest damped modes of f's linearisation first (default
        True): warnings, and an explicit scheme's solve ends 'unstable' once it blows up.
    observer : callable, optional
        observer(n, t, y) is called at every accepted step n (n = 0 is t0); returning a
        true value stops the solve with status 'stopped_by_observer', points 0..n kept.

    Returns
    -------
    Solution
        t (shape (n+1,)) and y (shape (d, n+1), column k is y(t_k), as in scipy's
        solve_ivp) are read-only views of frode's buffers, no copy; status ('success',
        'non_finite_rhs', 'nonlinear_solver_failed', 'unstable', 'insufficient_memory',
        'work_limit_exceeded', 'stopped_by_observer', 'step_size_too_small', ...),
        success, message (the cause with the step and t), failed_step, failed_time,
        warnings, stats (steps, accepted_steps, rejected_steps, calls, Newton iterations,
        seconds), history (what 'auto' chose), at(t) (interpolated values).
        A numerical failure is a status, never an exception: the points before the
        failing step are kept.

    Raises
    ------
    ValueError, TypeError
        Bad input: frode's message names the field, e.g.
        "Problem::alpha[0] = 2.5 is outside (0, 2]" or an unknown scheme name.
    CallbackError
        f, jac or observer raised: re-raised after the solve, with the partial Solution
        as .solution and the original exception as __cause__.

    Notes
    -----
    The solve runs with the GIL released and takes it back for each callback, so solves
    in separate Python threads run their C++ parts concurrently. Every Python call costs
    ~1 us or more: a problem given as expressions (a problem file) runs with no Python in
    the loop (docs/python.md, "Speed").

    Example
    -------
    >>> import frode
    >>> sol = frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, h=2**-10)
    >>> sol.status, float(sol.y[0, -1])          # E_0.5(-1) = 0.4275835...
    ('success', 0.42758...)
    """
    rtol, component_rtol = _tolerance("rtol", rtol)
    atol, component_atol = _tolerance("atol", atol)
    options = dict(scheme=scheme, history=history, nonlinear=nonlinear,
                   newton_jacobian=newton_jacobian, h=h, num_steps=num_steps,
                   mesh_grading=mesh_grading,
                   mesh=() if mesh is None else tuple(_vector("mesh", mesh).tolist()),
                   adaptive=bool(adaptive), rtol=rtol, atol=atol, component_rtol=component_rtol,
                   component_atol=component_atol, initial_step=initial_step,
                   min_step=min_step, max_step=max_step, max_steps=max_steps,
                   corrector_iterations=corrector_iterations,
                   soe_tolerance=soe_tolerance, soe_local_window=soe_local_window,
                   nonlinear_tolerance=nonlinear_tolerance, max_iterations=max_iterations,
                   memory_limit=memory_limit, max_work=max_work,
                   stability_probe=stability_probe, output_every=output_every)
    if problem is not None or problem_file is not None:
        given = [n for n, v in (("f", f), ("alpha", alpha), ("y0", y0), ("jac", jac),
                                ("jac_sparsity", jac_sparsity), ("dy0", dy0)) if v is not None]
        if given or (problem is not None and problem_file is not None):
            raise ValueError("give either f, alpha, y0 (a Python right-hand side) or one of "
                             f"problem / problem_file, not both (also given: {', '.join(given) or 'both'})")
        from ._problem import solve_expressions
        return _finish(*solve_expressions(problem, problem_file, parameters, T, observer, options))
    if parameters is not None:
        raise ValueError("parameters applies to problem files only (problem=, problem_file=)")
    if f is None or alpha is None or y0 is None or T is None:
        raise TypeError("solve() needs f, alpha, y0 and T (or problem= / problem_file=)")
    if not callable(f):
        raise TypeError(f"f must be callable, got {type(f).__name__}")
    if jac is not None and not callable(jac):
        raise TypeError(f"jac must be callable, got {type(jac).__name__}")
    if observer is not None and not callable(observer):
        raise TypeError(f"observer must be callable, got {type(observer).__name__}")
    if jac is not None and jac_sparsity is not None:
        raise ValueError("give jac (an analytic dense Jacobian) or jac_sparsity (sparse "
                         "finite differences), not both")
    y0 = _vector("y0", y0)
    d = y0.size
    alpha = _vector("alpha", alpha, d)
    dy0 = None if dy0 is None else _vector("dy0", dy0, d)
    rows, cols = _pattern(jac_sparsity, d)
    f_out = _takes_out_argument(f, 2) if inplace is None else bool(inplace)
    jac_out = jac is not None and _takes_out_argument(jac, 2)
    solution, exception = _frode._solve(f, f_out, alpha, y0, dy0, float(t0), float(T),
                                        complete_options(options), jac, jac_out, rows, cols,
                                        observer)
    return _finish(solution, exception)


def complete_options(options, defaults=None):
    """The options _frode reads: None keywords take `defaults` (a problem file's), then
    frode's; the mesh is h or num_steps, a mesh of one's own, or adaptive."""
    out = dict(options)
    own_mesh = out["adaptive"] or len(out["mesh"]) > 0
    for key in ("scheme", "history") + (() if own_mesh else ("h",)):
        if out[key] is None and defaults:
            out[key] = defaults.get(key)
    for key in ("scheme", "history"):
        if out[key] is None:
            out[key] = _DEFAULTS[key]
    if out["h"] is None and out["num_steps"] is None and not own_mesh:
        raise ValueError("give the step size h or num_steps (or mesh=, or adaptive=True)")
    out["h"] = 0.0 if out["h"] is None else float(out["h"])
    out["num_steps"] = 0 if out["num_steps"] is None else int(out["num_steps"])
    return out


def _finish(solution, exception):
    """Turns a solve's outcome into Python's conventions: refusals of bad input raise
    ValueError, a callback's exception is re-raised, warnings become SolverWarnings."""
    if exception is not None:
        if not isinstance(exception, Exception):
            raise exception  # KeyboardInterrupt, SystemExit: as they are
        raise CallbackError(solution.message, solution) from exception
    if solution.status in ("invalid_input", "unavailable"):
        raise ValueError(solution.message)
    for text in solution.warnings:
        warnings.warn(text, SolverWarning, stacklevel=3)
    return solution
