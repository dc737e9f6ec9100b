"""Adaptive steps and meshes of one's own from Python (docs/python.md, "Adaptive steps"):
frode.solve(adaptive=True, rtol, atol), mesh=, the accepted/rejected counts, the status
step_size_too_small, and frode.verify's tolerance study."""

import numpy as np
import pytest

import frode


def relaxation_exact(t, alpha=0.5):
    return frode.ml(alpha, 1.0, -np.asarray(t) ** alpha)


def test_adaptive_relaxation_meets_its_tolerance_and_counts_the_steps():
    sol = frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, scheme="pi2-implicit", adaptive=True,
                      rtol=1e-6, atol=1e-6)
    assert sol.status == "success", sol.message
    steps = sol.t.size - 1
    assert sol.stats["accepted_steps"] == steps == sol.stats["steps"]
    assert sol.stats["rejected_steps"] >= 0
    # The C++ tolerance study measured error_max / rtol = 2.2 at rtol 1e-6 (220 steps).
    error = np.max(np.abs(sol.y[0] - relaxation_exact(sol.t)))
    assert 1e-7 < error < 1e-5
    # The mesh refines near t0 (y - 1 ~ t^0.5) and coarsens after.
    h = np.diff(sol.t)
    assert h[0] < 1e-2 * h.max()  # measured 1.4e-5 against 1.1e-2
    assert sol.t[0] == 0.0 and sol.t[-1] == 1.0
    tighter = frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, scheme="pi2-implicit",
                          adaptive=True, rtol=1e-7, atol=1e-7)
    assert tighter.stats["accepted_steps"] > steps
    assert np.max(np.abs(tighter.y[0] - relaxation_exact(tighter.t))) < error / 2


def test_fixed_step_solves_report_no_accepted_or_rejected_steps():
    sol = frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, h=2**-6)
    assert sol.stats["accepted_steps"] == 0 and sol.stats["rejected_steps"] == 0


def test_per_component_tolerances():
    # Two identical relaxations: the local error estimates are equal, so the component with
    # the tighter atol decides every step, and atol = [1e-4, 1e-7] must build exactly the
    # mesh of atol = 1e-7 (whichever component has it), with more steps than 1e-4.
    def f(t, y):
        return -y
    y0 = [1.0, 1.0]

    def mesh(atol):
        sol = frode.solve(f, 0.5, y0, T=1.0, scheme="pi2-implicit", adaptive=True,
                          rtol=1e-12, atol=atol)
        assert sol.success, sol.message
        return sol.t
    tight, loose = mesh(1e-7), mesh(1e-4)
    assert tight.size > 2 * loose.size
    np.testing.assert_array_equal(mesh([1e-4, 1e-7]), tight)
    np.testing.assert_array_equal(mesh(np.array([1e-7, 1e-4])), tight)
    rtol_first = frode.solve(f, 0.5, y0, T=1.0, scheme="pi2-implicit", adaptive=True,
                             rtol=[1e-5, 1e-8], atol=1e-12)
    rtol_tight = frode.solve(f, 0.5, y0, T=1.0, scheme="pi2-implicit", adaptive=True,
                             rtol=1e-8, atol=1e-12)
    np.testing.assert_array_equal(rtol_first.t, rtol_tight.t)
    with pytest.raises(ValueError, match="component_atol has 3 entries"):
        frode.solve(f, 0.5, y0, T=1.0, scheme="pi2-implicit", adaptive=True,
                    atol=[1e-6, 1e-8, 1e-9])
    with pytest.raises(ValueError, match="rtol: expected a number or a 1-D array"):
        frode.solve(f, 0.5, y0, T=1.0, scheme="pi2-implicit", adaptive=True,
                    rtol=[[1e-6, 1e-6]])


def test_step_size_floor_is_a_status_with_the_points_kept():
    # D^0.8 y = y^2, y(0) = 1 blows up before T = 5: the steps shrink to min_step.
    sol = frode.solve(lambda t, y: y * y, 0.8, 1.0, T=5.0, scheme="pi2-implicit",
                      adaptive=True, rtol=1e-4, atol=1e-4, min_step=1e-7)
    assert sol.status == "step_size_too_small" and not sol.success
    assert "t = " in sol.message and "h = " in sol.message
    assert sol.t.size > 10 and sol.t[-1] < 5.0
    assert sol.failed_time == sol.t[-1]
    assert np.all(np.isfinite(sol.y)) and sol.y[0, -1] > 100.0
    limited = frode.solve(lambda t, y: -y, 0.5, 1.0, T=10.0, scheme="pi2-implicit",
                          adaptive=True, rtol=1e-8, atol=1e-8, max_steps=20)
    assert limited.status == "step_size_too_small" and "max_steps = 20" in limited.message
    assert limited.t.size == 21


def test_adaptive_refusals_name_the_cause():
    with pytest.raises(ValueError, match="scheme 'flmm-bdf2' needs a uniform mesh"):
        frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, scheme="flmm-bdf2", adaptive=True)
    with pytest.raises(ValueError, match="step_size"):
        frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, h=0.01, scheme="abm", adaptive=True)
    with pytest.raises(ValueError, match="rtol"):
        frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, scheme="abm", adaptive=True, rtol=0.0)
    with pytest.raises(ValueError, match="give the step size h or num_steps"):
        frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0)


def test_mesh_of_ones_own_and_graded_mesh():
    mesh = np.concatenate(([0.0], np.geomspace(1e-6, 1.0, 200)))
    sol = frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, scheme="pi2-implicit", mesh=mesh)
    assert sol.success, sol.message
    np.testing.assert_array_equal(sol.t, mesh)
    uniform = frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, scheme="pi2-implicit",
                          num_steps=200)
    graded = frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, scheme="pi2-implicit",
                         num_steps=200, mesh_grading=2.0, history="direct")
    error = {name: np.max(np.abs(s.y[0] - relaxation_exact(s.t)))
             for name, s in (("mesh", sol), ("uniform", uniform), ("graded", graded))}
    # The t^alpha layer at t0: both refined meshes beat the uniform one on the same N.
    assert error["graded"] < error["uniform"] / 5, error
    assert error["mesh"] < error["uniform"] / 5, error
    with pytest.raises(ValueError, match=r"mesh\[2\]"):
        frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, scheme="pi2-implicit",
                    mesh=[0.0, 0.5, 0.5, 1.0])


def test_verify_tolerance_study():
    report = frode.verify("relaxation", "pi2-implicit", 0.5, adaptive=True,
                          rtol=[1e-4, 1e-5, 1e-6])
    assert report["study"] == "tolerance" and report["atol"] == "rtol"
    (run,) = report["runs"]
    errors = [row["error_max"] for row in run["rows"]]
    assert errors[0] > errors[1] > errors[2]
    assert all(row["status"] == "success" for row in run["rows"])
    assert 0.55 < run["slope_max"] < 1.1 and run["verdict"] == "ok"
    assert len(report["table"]) == 3 and report["table"][0]["rtol"] == 1e-4
    assert report["table"][2]["accepted_steps"] > report["table"][0]["accepted_steps"]
    with pytest.raises(ValueError, match=r"rtol\[1\] = 0 is outside"):
        frode.verify("relaxation", "pi2-implicit", 0.5, adaptive=True, rtol=[1e-4, 0.0])
    with pytest.raises(ValueError, match="scheme 'flmm-bdf2' needs a uniform mesh"):
        frode.verify("relaxation", "flmm-bdf2", 0.5, adaptive=True, rtol=1e-4)
    with pytest.raises(ValueError, match="kmax belongs to the h study"):
        frode.verify("relaxation", "abm", 0.5, adaptive=True, kmax=6)


@pytest.mark.skipif(not frode._frode.with_problem_files, reason="built without problem files")
def test_adaptive_problem_file_solves_without_a_step_size():
    import os
    path = os.path.join(os.environ.get("FRODE_SOURCE_DIR", "."), "examples", "problems",
                        "relaxation.yaml")
    sol = frode.solve(problem_file=path, scheme="pi2-implicit", adaptive=True, rtol=1e-6,
                      atol=1e-6)
    # The same problem as the Python right-hand side above (with the file's symbolic
    # Jacobian instead of differences, so Newton's rounding differs): the same number of
    # steps and the same accuracy.
    python = frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, scheme="pi2-implicit",
                         adaptive=True, rtol=1e-6, atol=1e-6)
    assert sol.success and sol.stats["accepted_steps"] == python.stats["accepted_steps"]
    error = np.max(np.abs(sol.y[0] - relaxation_exact(sol.t)))
    error_python = np.max(np.abs(python.y[0] - relaxation_exact(python.t)))
    assert error == pytest.approx(error_python, rel=0.01)
