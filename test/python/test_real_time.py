"""The real-time pieces from Python: the MHE and the EKF fed sample by sample equal the
offline estimate of the same log (which runs the same C++ estimator over it), and the NMPC
balances gravity and the force it is given."""

import copy
import pickle

import numpy as np
import pytest

import proxima


def feed(estimator, log):
    """Every row of a log into an estimator; the force and its sigma per row."""
    forces, sigmas = [], []
    for i in range(len(log)):
        row = lambda *names: np.array([log[n][i] for n in names])  # noqa: E731
        update = estimator.update(log["t"][i], row("x", "y", "z"), row("vx", "vy", "vz"),
                                  log["thrust"][i], row("roll", "pitch", "yaw"))
        forces.append(update.force)
        sigmas.append(np.sqrt(np.diag(update.covariance)[6:9]))
    return np.array(forces), np.array(sigmas)


@pytest.mark.parametrize("kind", ["mhe", "ekf"])
def test_sample_by_sample_equals_the_offline_estimate(log, kind):
    # A real-time estimator holds each sample's input over the next interval.
    offline = proxima.estimate(log, estimator=kind, tune=False, rate=0, interval_input="held")
    options = copy.copy(offline.estimator_options)
    options.compute_covariance = True  # as the offline job sets it
    make = proxima.MovingHorizonEstimator if kind == "mhe" else proxima.EkfForceObserver
    forces, sigmas = feed(make(mass=offline.mass, options=options), proxima.read_log(log))
    table = offline.table
    np.testing.assert_allclose(forces, np.c_[table["fx"], table["fy"], table["fz"]],
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(sigmas, np.c_[table["sigma_fx"], table["sigma_fy"],
                                             table["sigma_fz"]], rtol=0, atol=1e-12)


def test_estimator_options_validate_with_the_cpp_rule_and_pickle():
    options = proxima.estimator_options("fast", mass=1.2, window=25, loss="huber")
    assert options.window == 25 and options.loss == "huber"
    restored = pickle.loads(pickle.dumps(options))
    assert restored.window == 25 and restored.loss == "huber"
    np.testing.assert_array_equal(restored.process_weight, options.process_weight)
    options.force_model = "force-rate"
    assert options.states == 12 and options.process_weight.shape == (12,)
    options.window = 0
    with pytest.raises(ValueError, match="window"):
        proxima.MovingHorizonEstimator(mass=1.2, options=options)
    with pytest.raises(ValueError, match="unknown"):
        options.loss = "quadratic"
    with pytest.raises(TypeError, match="unknown option 'windows'"):
        proxima.estimator_options(windows=3)


def test_the_estimator_finds_a_constant_push():
    """A vehicle hovering still while 1.0 N pushes it along x (and its thrust tilts to
    hold it): the estimate converges to the push."""
    mass, g = 1.4, 9.80665
    push = np.array([1.0, 0.0, -0.5])
    thrust_vector = np.array([0.0, 0.0, mass * g]) - push
    thrust = np.linalg.norm(thrust_vector)
    pitch = np.arctan2(thrust_vector[0], thrust_vector[2])  # body z tilted towards +x
    mhe = proxima.MovingHorizonEstimator(mass=mass, options=proxima.estimator_options(mass=mass))
    for k in range(300):
        update = mhe.update(0.01 * k, np.zeros(3), np.zeros(3), thrust, [0.0, pitch, 0.0])
    assert update.status in ("converged", "iteration_limit")
    np.testing.assert_allclose(update.force, push, atol=1e-3)


def test_nmpc_balances_gravity_and_the_force():
    mass, g = 1.4, 9.80665
    # The input cost centred on the equilibrium (the default), so the plan at the
    # set-point is the equilibrium itself.
    nmpc = proxima.NonlinearMpc(proxima.nmpc_options(), mass=mass)
    setpoint = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    nmpc.set_setpoint(setpoint)
    force = np.array([0.6, 0.0, 2.0])
    nmpc.set_force(force)
    for _ in range(50):  # at the set-point: the plan converges to the equilibrium
        nmpc.preparation()
        step = nmpc.feedback(setpoint)
    assert step.status == "solved"
    thrust, roll, pitch, _ = step.input
    # Thrust along the body z axis, rotated by roll then pitch, plus the force, is m g.
    body_z = np.array([np.cos(roll) * np.sin(pitch), -np.sin(roll), np.cos(roll) * np.cos(pitch)])
    np.testing.assert_allclose(thrust * body_z + force, [0.0, 0.0, mass * g], atol=1e-6)
    np.testing.assert_allclose(nmpc.predicted_state(nmpc.horizon), setpoint, atol=1e-6)
    with pytest.raises(IndexError):
        nmpc.predicted_state(nmpc.horizon + 1)
    # Below the set-point it climbs: more thrust than the balance.
    nmpc.reset()
    low = setpoint - np.array([0, 0, 0.2, 0, 0, 0])
    assert nmpc.feedback(low).input[0] > thrust


def test_nmpc_options_are_checked_by_the_constructor():
    with pytest.raises(ValueError, match="horizon"):
        proxima.NonlinearMpc(proxima.nmpc_options(horizon=0), mass=1.4)
    with pytest.raises(ValueError):
        proxima.NonlinearMpc(proxima.NmpcOptions(), mass=-1.0)


def test_nmpc_under_a_known_ceiling_balances_gravity_with_the_ceilings_gain():
    """The proximity-aware NMPC: at a set-point 5 cm below the ceiling the plan's thrust times
    the ceiling's gain there carries the weight, less thrust than in free air."""
    mass, g = 1.4, 9.80665
    setpoint = np.array([0.0, 0.0, 2.45, 0.0, 0.0, 0.0])
    ceiling = proxima.CeilingKnowledge(height=2.5, alpha=1.1)
    nmpc = proxima.NonlinearMpc(proxima.nmpc_options(), mass=mass)
    nmpc.set_setpoint(setpoint)
    nmpc.set_ceiling(ceiling)
    assert nmpc.has_ceiling
    for _ in range(50):
        nmpc.preparation()
        step = nmpc.feedback(setpoint)
    assert step.status == "solved"
    thrust, roll, pitch, _ = step.input
    gain = proxima.ceiling_thrust_gain(ceiling, setpoint[2], roll, pitch)
    assert gain > 1.1  # the pull is strong at 5 cm
    np.testing.assert_allclose(thrust * gain, mass * g, rtol=1e-6)
    nmpc.set_ceiling(None)  # the force alone: the free-air balance again
    nmpc.reset()
    for _ in range(50):
        nmpc.preparation()
        step = nmpc.feedback(setpoint)
    np.testing.assert_allclose(step.input[0], mass * g, rtol=1e-6)
    with pytest.raises(ValueError, match="rotor radius"):
        nmpc.set_ceiling(proxima.CeilingKnowledge(height=2.5, rotor_radius=0.0))
    with pytest.raises(ValueError, match="ceiling model"):
        proxima.CeilingKnowledge(height=2.5, ceiling_model="wall")


def _constrained_steps(options):
    """(steps with a bound binding, of them solved by the active set) in a closed loop held on
    a soft height bound 5 cm below the set-point."""
    upper = np.array(options.state_upper)
    upper[2] = 0.95
    options.state_upper = upper
    nmpc = proxima.NonlinearMpc(options, mass=1.4)
    nmpc.set_setpoint([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    x = np.array([0.0, 0.0, 0.9, 0.0, 0.0, 0.0])
    constrained = by_active_set = 0
    for k in range(300):
        step = nmpc.feedback(x)
        assert step.status == "solved", k
        if k >= 100 and step.constraints_active:
            constrained += 1
            by_active_set += step.qp_iterations == 0
        x = nmpc.predicted_state(1)
        nmpc.preparation()
    return constrained, by_active_set


def test_qp_options_reach_the_nmpcs_solver():
    """Warm-started, the active set solves the held steps; without the warm start every one
    runs the interior point. A negative budget is refused by name."""
    constrained, by_active_set = _constrained_steps(proxima.nmpc_options())
    assert constrained >= 150 and by_active_set >= 0.9 * constrained
    cold = proxima.nmpc_options()
    cold.qp.warm_start = False
    constrained, by_active_set = _constrained_steps(cold)
    assert constrained >= 150 and by_active_set == 0
    bad = proxima.nmpc_options()
    bad.qp.active_set_budget = -1
    with pytest.raises(ValueError, match="active_set_budget"):
        proxima.NonlinearMpc(bad, mass=1.4)
