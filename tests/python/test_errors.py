"""Usage errors raise ValueError/TypeError with frode's message; numerical outcomes are
statuses; an exception in f is re-raised after the solve with the partial Solution."""

import numpy as np
import pytest

import frode


def decay(t, y):
    return -y


@pytest.mark.parametrize("kwargs, message", [
    (dict(alpha=2.5), r"alpha\[0\] = 2.5"),
    (dict(h=-1.0), "step_size"),
    (dict(scheme="rk4"), "unknown scheme 'rk4'"),
    (dict(history="fast"), "history"),
    (dict(nonlinear="broyden"), "newton, fixed-point or kinsol"),
    (dict(y0=[1.0, 2.0], alpha=[0.5, 0.5, 0.5]), "3 values for 2 components"),
    (dict(h=None), "give the step size h or num_steps"),
])
def test_bad_input_raises_value_error_naming_the_field(kwargs, message):
    args = dict(f=decay, alpha=0.5, y0=1.0, T=1.0, h=0.1)
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        frode.solve(**args)


def test_type_errors():
    with pytest.raises(TypeError, match="f must be callable"):
        frode.solve(3.0, 0.5, 1.0, T=1.0, h=0.1)
    with pytest.raises(TypeError):
        frode.solve(decay, 0.5, 1.0, T=1.0, h=0.1, no_such_option=1)


def test_exception_in_f_is_reraised_with_the_partial_solution():
    def f(t, y):
        if t > 0.5:
            raise ZeroDivisionError("user f failed on purpose")
        return -y

    with pytest.raises(frode.CallbackError, match="user f failed on purpose") as info:
        frode.solve(f, 0.5, 1.0, T=1.0, h=2**-4, stability_probe=False)
    error = info.value
    assert isinstance(error.__cause__, ZeroDivisionError)
    assert error.__cause__.__traceback__ is not None  # where f failed
    sol = error.solution
    assert sol.status == "callback_failed"
    assert error.step == sol.failed_step and error.t == sol.failed_time
    assert "step" in str(error) and "ZeroDivisionError" in str(error)
    # Every step before the failing one is kept: t_n <= 0.5 < t of the failing call.
    assert sol.num_points == error.step and sol.t[-1] <= 0.5 < error.t + 1e-12
    assert np.all(np.isfinite(sol.y))


def test_wrong_shape_from_f_is_a_callback_error():
    with pytest.raises(frode.CallbackError, match=r"shape \(3,\), expected \(2,\)") as info:
        frode.solve(lambda t, y: np.zeros(3), 0.5, [1.0, 1.0], T=1.0, h=0.1)
    assert isinstance(info.value.__cause__, ValueError)


def test_non_finite_f_is_a_status_not_an_exception():
    sol = frode.solve(lambda t, y: np.nan if t > 0.3 else -y[0], 0.5, 1.0, T=1.0, h=0.1,
                      stability_probe=False)
    assert sol.status == "non_finite_rhs" and not sol.success
    assert "t = " in sol.message and sol.failed_step is not None
    assert sol.num_points == sol.failed_step


def test_keyboard_interrupt_passes_through():
    def f(t, y):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        frode.solve(f, 0.5, 1.0, T=1.0, h=0.1)


def test_exception_in_jac_and_observer():
    def jac(t, y):
        raise RuntimeError("no Jacobian today")

    with pytest.raises(frode.CallbackError, match="no Jacobian today"):
        frode.solve(decay, 0.5, 1.0, T=1.0, h=0.1, scheme="pi1-implicit", jac=jac)

    def observer(n, t, y):
        if n == 3:
            raise LookupError("observer gave up")

    with pytest.raises(frode.CallbackError, match="observer gave up") as info:
        frode.solve(decay, 0.5, 1.0, T=1.0, h=0.1, observer=observer)
    assert info.value.solution.num_points == 4  # step 3 was computed before its observer ran


def test_work_limit_is_a_status():
    sol = frode.solve(decay, 0.5, 1.0, T=1.0, h=1e-4, history="direct", max_work=1e6)
    assert sol.status == "work_limit_exceeded" and sol.num_points == 0
    assert "max_work" in sol.message


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(alpha=0.0), ValueError, "alpha = 0.0: must be finite and > 0"),
    (dict(gamma=-1.0), ValueError, "gamma"),
    (dict(beta=np.inf), ValueError, "beta"),
    (dict(derivative=-1), ValueError, "derivative"),
    (dict(accuracy="fast"), ValueError, "accuracy"),
    (dict(z="abc"), TypeError, "numeric"),
])
def test_ml_usage_errors(kwargs, error, message):
    args = dict(alpha=0.5, beta=1.0, z=[0.5])
    args.update(kwargs)
    with pytest.raises(error, match=message):
        frode.ml(**args)


def test_verify_and_automobile_usage_errors_name_the_keyword():
    with pytest.raises(ValueError, match="kmin"):
        frode.verify("relaxation", "abm", 0.5, kmin=8, kmax=4)
    with pytest.raises(ValueError, match="no-such-problem"):
        frode.verify("no-such-problem")
    with pytest.raises(ValueError, match="controller.alpha"):
        frode.automobile.simulate({"controller": {"alpha": 5.0}}, robustness=False)
