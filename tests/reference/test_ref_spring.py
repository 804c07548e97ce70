# SPDX-License-Identifier: MIT
"""One mass on a spring from a nail (k = 2 N/m, m = 0.01 kg, omega = 14.14
rad/s), released at rest at its rest length so it oscillates about the static
stretch m g / k = 4.9 cm: its period (undamped and damped) and the decay of
its envelope, in libmss and in Box2D.

Each engine's own discrete model explains its deviation from the analytic
value: semi-implicit Euler's amplification matrix for libmss (docs/physics.md) and
the soft-step model libmss.box2d.box2d_spring_mode for Box2D."""

import math

import pytest

import ref_runs as R

# Measurement: zero crossings are interpolated linearly between 60 Hz frames;
# for the damped wave (x'' = -2 zeta omega x' at a crossing) that misplaces a
# crossing by at most zeta omega dt^2 / 4 = 2e-4 s, nearly the same in every
# cycle, which over the fitted 4 cycles (1.8 s) is 1e-4 of the period; 2e-4
# relative covers it.
PERIOD_MEASURE = 2e-4
# Decay: a log-linear fit of parabola-refined peaks down to 1e-3 of the first;
# Box2D's float32 positions (6e-8 m) are 1.2e-3 of the smallest peak, spread
# over the fit's 7 e-folds.
DECAY_MEASURE = 5e-4


@pytest.mark.parametrize("zeta", R.PERIOD_ZETAS)
def test_spring_period_matches_analytic_and_box2d(zeta):
    """Physics: a damped oscillator's period is T = 2 pi / omega_d,
    omega_d = omega sqrt(1 - zeta^2) (docs/physics.md): 0.4443 s undamped,
    0.4534 s at zeta = 0.2 (c_s = 0.057 N s/m). Both engines run with
    omega h <= 0.1 (libmss 0.039, Box2D 0.015) and must be within 1% of it
    and of each other."""
    mss = R.spring_period(R.LIBMSS, zeta)
    b2 = R.spring_period(R.BOX2D, zeta)
    assert mss["omega_h"] <= 0.1 and b2["omega_h"] <= 0.1
    # Each engine measures what its own step predicts (the discrete periods
    # differ from T by -(omega h)^2 / 24 - zeta omega h / 2 for libmss and by
    # about (omega h)^2 / 2 + 1.7 zeta omega h for Box2D's soft step).
    assert mss["period"] == pytest.approx(mss["discrete"], rel=PERIOD_MEASURE)
    assert b2["period"] == pytest.approx(b2["discrete"], rel=PERIOD_MEASURE)
    # So against the analytic period each is off by its model's error plus
    # the measurement, and that is inside the 1% the specification allows.
    for r in (mss, b2):
        tol = abs(r["discrete"] / r["analytic"] - 1.0) + PERIOD_MEASURE
        assert tol < 0.01
        assert r["period"] == pytest.approx(r["analytic"], rel=tol)
    # And the two engines differ by the difference of their models.
    tol = abs(mss["discrete"] / b2["discrete"] - 1.0) + 2 * PERIOD_MEASURE
    assert tol < 0.01
    assert mss["period"] == pytest.approx(b2["period"], rel=tol)


def test_damped_envelope_decays_at_zeta_omega():
    """Physics: with spring damping c_s the envelope decays as
    exp(-zeta omega t), zeta omega = c_s / (2 m) = 0.5 /s for the report's
    c_s = 0.01 (docs/physics.md). libmss (semi-implicit Euler, damping explicit,
    |lambda|^2 = 1 - 2 zeta omega h) decays at -ln(1 - 2 zeta omega h) / (2 h)
    = 0.5014 /s. Box2D's soft step dissipates even at zero damping, about
    omega^2 h = 0.83 /s at its 4 sub-steps (two backward-Euler-like passes per
    sub-step, each omega^2 h / 2), so its rate lies in the band
    [zeta omega, zeta omega + omega^2 h] = [0.5, 1.33] /s."""
    mss = R.damped_decay(R.LIBMSS)
    b2 = R.damped_decay(R.BOX2D)
    sigma = mss["analytic"]
    assert sigma == pytest.approx(0.5, rel=1e-12)
    # libmss: its discrete rate, which is off zeta omega by zeta omega h = 0.28%
    assert mss["rate"] == pytest.approx(mss["discrete"], rel=DECAY_MEASURE)
    tol = abs(mss["discrete"] / sigma - 1.0) + DECAY_MEASURE
    assert mss["rate"] == pytest.approx(sigma, rel=tol)
    # Box2D: inside the band, and where its soft-step model puts it
    assert sigma < b2["rate"] <= sigma + b2["soft_step_rate"]
    assert b2["rate"] == pytest.approx(b2["discrete"], rel=DECAY_MEASURE)


def test_undamped_spring_keeps_its_amplitude_only_in_libmss():
    """Physics: an undamped spring conserves energy, so its envelope does not
    decay (rate 0). Semi-implicit Euler conserves a modified energy exactly
    (docs/physics.md): libmss's rate is 0 to the fit's resolution. Box2D's soft
    step decays at ln(1 + (omega h)^2) / h = 0.832 /s (4 sub-steps): at least
    half of its omega^2 h bound, at most all of it."""
    mss = R.damped_decay(R.LIBMSS, 0.0)
    b2 = R.damped_decay(R.BOX2D, 0.0)
    # a 4 s fit at 5e-4 relative resolution of a 0.5 /s-scale rate
    assert abs(mss["rate"]) < DECAY_MEASURE * 0.5
    bound = b2["soft_step_rate"]
    assert 0.5 * bound < b2["rate"] <= bound
    assert b2["rate"] == pytest.approx(math.log(1.0 + b2["omega_h"] ** 2) / b2["h"], rel=DECAY_MEASURE)
