"""frode.verify: convergence-order studies on the catalog problems, as `frode verify`, and
tolerance studies of adaptive solves (`frode verify --adaptive`)."""

from . import _cli, _frode

_TABLE_COLUMNS = ("k", "h", "steps", "error_final", "error_max", "order", "order_max",
                  "seconds", "status")
_TOLERANCE_COLUMNS = ("rtol", "atol", "accepted_steps", "rejected_steps", "rhs_evaluations",
                      "h_min", "h_max", "error_final", "error_max", "ratio", "slope", "within",
                      "seconds", "status")
_RUN_KEYS = {"order": ("expected_order", "fitted_order", "verdict"),
             "tolerance": ("slope_final", "slope_max", "ratio_min", "ratio_max", "verdict")}


def _alpha_text(alpha):
    """0.5 -> '0.5'; [0.5, 0.8] -> '0.5,0.8' (one run each); [(0.3, 0.7)] -> '0.3/0.7'."""
    if isinstance(alpha, (int, float)):
        return repr(float(alpha))
    return ",".join("/".join(repr(float(a)) for a in entry) if isinstance(entry, (tuple, list))
                    else repr(float(entry)) for entry in alpha)


def _names(value):
    return value if isinstance(value, str) or value is None else ",".join(value)


def verify(problem=None, scheme=None, alpha=None, *, problem_file=None, parameters=None,
           history=None, kmin=None,
           kmax=None, T=None, lam=None, dy0=None, nx=None, fit_rows=None, tolerance=None,
           cross_check=False, rational=None, rational_band=None, rational_order=None,
           nonlinear=None, jacobian=None, adaptive=False, rtol=None, atol=None,
           ratio_limit=None, out=None):
    """Convergence-order study on a catalog problem with an exact solution: `frode verify`.

    Solves `problem` with h = 2^-kmin .. 2^-kmax for each scheme, history strategy and
    order, measures the error at T against the exact solution, fits the observed order over
    the finest rows and compares it with the order the scheme declares for the problem's
    regularity (docs/verification.md). This runs the CLI's own code in-process, so the
    report is exactly its verify.json, and `out` writes the same files.

    Parameters (None keeps `frode verify`'s default, shown in brackets)
    ----------
    problem : str
        A catalog problem: frode.catalog_problems() ['relaxation'].
    problem_file : str or path
        A problem file instead (docs/problem-files.md): its exact solution, or
        self-convergence when it has none; its defaults fill scheme, history and T when
        not given. parameters={name: value} overrides the file's parameters.
    scheme : str or list of str
        Scheme name(s) or 'all' ['abm'].
    alpha : float, list of floats, or list of tuples
        One run per entry; a tuple is a multi-order system's orders [0.5].
    history : str or list of str
        'direct', 'fft', 'soe' or 'all' ['direct'; with cross_check every available one].
    kmin, kmax : int
        The coarsest and finest h = 2^-k [4, 10].
    T : float
        Final time [1]. lam: relaxation rate [-1]; dy0: y'(0) for orders above 1;
        nx: heat grid points [100].
    fit_rows, tolerance :
        Rows in the fitted order [4] and the flagging tolerance on |fitted - expected| [0.1].
    cross_check : bool
        Also compare the schemes and history strategies with each other on h = 2^-kmax,
        with the rational-approximation route (`rational`: 'oustaloup', 'carlson' or
        'none'; `rational_band`: (low, high) in rad/s; `rational_order`).
    nonlinear, jacobian : str
        Implicit steps' solver ('newton', 'kinsol', 'fixed-point') and Newton Jacobian ('auto',
        'dense', 'sparse', 'fd').
    adaptive : bool
        A tolerance study of adaptive solves instead of the h study (docs/adaptive.md,
        "Tolerance study"): one solve per rtol, the error against rtol, the slope of
        log(error) against log(rtol) (ideal 1) and the verdict on error/rtol within
        [1/ratio_limit, ratio_limit]. kmin, kmax, fit_rows, tolerance and cross_check
        belong to the h study and are refused with it.
    rtol : float or list of floats
        adaptive: the relative tolerances, each in [1e-14, 1) [1e-4, 1e-5, ..., 1e-10].
    atol : float or list of floats
        adaptive: one absolute tolerance for every row, or one per rtol [atol = rtol].
    ratio_limit : float
        adaptive: the band of the verdict, > 1 [10: "error within 10x of rtol"].
    out : str or path, optional
        Write verify.csv, verify.json, runs/*.csv and error-alpha*.png (gnuplot) there.

    Returns
    -------
    dict
        verify.json's content: 'problem', 'description', 'regularity', 'runs' (per run:
        'scheme', 'history', 'alpha', 'rows' (k, h, steps, error_final, error_max, order,
        order_max, seconds, status, message), 'expected_order', 'fitted_order', 'verdict'
        ('ok', 'MISMATCH', 'no-fit'), 'fit_range'), 'cross_check' when asked; plus
        'table': one dict per row with its run's scheme, history, alpha, expected and
        fitted order and verdict (verify.csv's columns), 'warnings' and 'errors': the
        lines the command printed (failed solves, stability-probe warnings, files it could
        not write). A failed solve is a row status, not an exception.
        With adaptive=True: 'study' is 'tolerance', each run has 'rows' (rtol, atol,
        accepted_steps, rejected_steps, rhs_evaluations, h_min, h_max, error_final,
        error_max, ratio, slope, within, seconds, status), 'slope_final', 'slope_max',
        'ratio_min', 'ratio_max' and 'verdict' ('ok', 'OUTSIDE', 'no-rows'); 'table' has
        those columns.

    Raises
    ------
    ValueError: an unknown problem or scheme, kmin > kmax, bad orders, a tolerance outside
    its range, adaptive with a scheme that has no adaptive steps: the CLI's message with
    keyword names.
    """
    if problem_file is not None and not _frode.with_problem_files:
        raise RuntimeError("frode was built without problem files (FRODE_WITH_PROBLEM_FILES=OFF)")
    if parameters is not None and problem_file is None:
        raise ValueError("parameters applies to problem files only (problem_file=)")
    params = None if parameters is None else _cli.Repeated(f"{k}={float(v)!r}" for k, v in parameters.items())
    options = {"problem": problem, "problem_file": None if problem_file is None else str(problem_file),
               "param": params, "scheme": _names(scheme),
               "alpha": None if alpha is None else _alpha_text(alpha),
               "history": _names(history), "kmin": kmin, "kmax": kmax, "T": T, "lambda": lam,
               "dy0": dy0, "nx": nx, "fit_rows": fit_rows, "tolerance": tolerance,
               "cross_check": cross_check, "rational": rational,
               "rational_band": rational_band, "rational_order": rational_order,
               "nonlinear": nonlinear, "jacobian": jacobian, "adaptive": bool(adaptive),
               "rtol": rtol, "atol": atol, "ratio_limit": ratio_limit,
               "out": None if out is None else str(out), "json": True, "quiet": True}
    result = _cli.run(["verify"], options)
    report = result.report
    study = report.get("study", "order")
    columns = _TOLERANCE_COLUMNS if study == "tolerance" else _TABLE_COLUMNS
    report["table"] = [
        dict({"scheme": run["scheme"], "history": run["history"], "alpha": run["alpha"]},
             **{k: run[k] for k in _RUN_KEYS[study]}, **{c: row.get(c) for c in columns})
        for run in report["runs"] for row in run["rows"]]
    report["warnings"] = result.warnings
    report["errors"] = result.errors
    return report
