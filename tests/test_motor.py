"""The motor models: calibration, transients, brake and coast, clamping, encoders."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nxtemu.brick.drivetrain import Drivetrain
from nxtemu.robot.config import PAPER_ROBOT, DisturbanceConfig, MotorConfig, RobotConfig, WheelConfig
from nxtemu.robot.motor import SETTLED_RAD, Motor, Segment, SpeedProfile, targets

TAU = PAPER_ROBOT.motor.time_constant_s
# Relative round-off allowed on closed-form values: a few dozen float operations.
EXACT = 1e-12


def calibrated(power: float) -> float:
    """The paper's calibration power = 0.1010 deg/s + 0.4372, solved for the speed in rad/s."""
    return math.radians((power - 0.4372) / 0.1010)


def robot(**motor: object) -> RobotConfig:
    return dataclasses.replace(PAPER_ROBOT, motor=MotorConfig(**motor))


def test_steady_state_is_the_papers_calibration():
    motor = Motor(PAPER_ROBOT)
    motor.command(50)
    motor.advance(40 * TAU)  # e^-40 ~ 4e-18: the transient is gone
    assert motor.speed == pytest.approx(calibrated(50), rel=EXACT)
    assert math.degrees(motor.speed) == pytest.approx(490.7208, abs=1e-4)


def test_exponential_start_in_closed_form_whatever_the_steps():
    one, many = Motor(PAPER_ROBOT), Motor(PAPER_ROBOT)
    one.command(70)
    many.command(70)
    one.advance(0.3)
    for _ in range(100):
        many.advance(0.003)
    w = calibrated(70)
    assert one.speed == pytest.approx(w * (1 - math.exp(-0.3 / TAU)), rel=EXACT)
    assert one.angle == pytest.approx(w * (0.3 - TAU * (1 - math.exp(-0.3 / TAU))), rel=EXACT)
    assert many.angle == pytest.approx(one.angle, rel=EXACT)
    assert many.speed == pytest.approx(one.speed, rel=EXACT)


def test_negative_power_mirrors_positive():
    forward, backward = Motor(PAPER_ROBOT), Motor(PAPER_ROBOT)
    forward.command(40)
    backward.command(-40)
    forward.advance(0.5)
    backward.advance(0.5)
    assert backward.speed == -forward.speed
    assert backward.angle == -forward.angle
    # Floor: -x reads -ceil(x), still within one count of the true angle.
    assert backward.encoder == -forward.encoder - 1


def test_clamping_is_reported_and_counted():
    train = Drivetrain(PAPER_ROBOT)
    assert train.set_power(1, 150) is True and train.applied_power(1) == 100
    assert train.set_power(1, -101) is True and train.applied_power(1) == -100
    assert train.set_power(1, 100) is False and train.applied_power(1) == 100
    assert train.set_power(1, -100) is False
    assert train.clamp_count == 2


def test_power_below_the_offset_or_deadband_does_not_turn():
    still = Motor(robot(deadband=8.0))
    still.command(7)
    still.advance(1.0)
    assert still.speed == 0.0 and still.encoder == 0
    moving = Motor(robot(deadband=8.0))
    moving.command(8)
    moving.advance(40 * TAU)
    assert moving.speed == pytest.approx(calibrated(8), rel=EXACT)


@pytest.mark.parametrize("battery", [7.2, 8.1, 9.6])
def test_speed_scales_with_battery_voltage(battery):
    motor = Motor(robot(battery_v=battery, nominal_v=9.0))
    motor.command(60)
    motor.advance(40 * TAU)
    assert motor.speed == pytest.approx(calibrated(60) * battery / 9.0, rel=EXACT)


@pytest.mark.parametrize("coast, tau", [(False, 0.05), (True, 0.5)])
def test_brake_and_coast_decay_with_their_time_constants(coast, tau):
    motor = Motor(PAPER_ROBOT)
    motor.command(50)
    motor.advance(40 * TAU)
    w0 = motor.speed
    motor.coast = coast
    motor.command(0)
    motor.advance(0.1)
    assert motor.speed == pytest.approx(w0 * math.exp(-0.1 / tau), rel=EXACT)


def test_brake_stops_sooner_than_coast():
    speeds = []
    for coast in (False, True):
        motor = Motor(PAPER_ROBOT)
        motor.command(80)
        motor.advance(1.0)
        motor.coast = coast
        motor.command(0)
        motor.advance(0.2)
        speeds.append(motor.speed)
    assert speeds[0] < 0.05 * speeds[1]


def test_reset_encoder_counts_from_the_new_zero():
    motor = Motor(PAPER_ROBOT)
    motor.command(50)
    motor.advance(1.0)
    assert motor.encoder > 400
    at_reset = motor.angle
    motor.reset_encoder()
    assert motor.encoder == 0
    motor.advance(0.5)
    assert motor.encoder == math.floor(math.degrees(motor.angle - at_reset))


@settings(max_examples=200, deadline=None)
@given(st.integers(-100, 100), st.floats(0.0, 3.0))
def test_encoder_is_an_integer_within_one_count_of_the_angle(power, seconds):
    motor = Motor(PAPER_ROBOT)
    motor.command(power)
    motor.advance(seconds)
    count, degrees = motor.encoder, math.degrees(motor.angle)
    assert isinstance(count, int)
    # Floored, with the encoder's 1e-9 degree allowance for round-off on whole degrees.
    assert -1e-9 <= degrees - count < 1.0


def test_encoder_noise_is_seeded_integer_and_held_between_events():
    noisy = RobotConfig(disturbances=DisturbanceConfig(encoder_noise_counts=2.0))

    def reads(seed: int) -> list[int]:
        motor = Motor(noisy, rng=np.random.default_rng(seed))
        motor.command(30)
        out = []
        for _ in range(50):
            motor.advance(0.03)
            assert motor.encoder == motor.encoder  # one value per instant
            out.append(motor.encoder - math.floor(math.degrees(motor.angle) + 1e-9))
        return out

    assert reads(1) == reads(1)
    assert reads(1) != reads(2)
    assert any(reads(1)) and all(isinstance(n, int) for n in reads(1))


DC = robot(model="dc")
DC_CFG = DC.motor


def dc_steady(power: float, cfg: MotorConfig = DC_CFG) -> float:
    """J dw/dt = 0: Kt/Rm u = (Kt Kb / Rm + fm) w + Fc."""
    drive = cfg.kt / cfg.rm * power / 100 * cfg.battery_v
    return (drive - cfg.coulomb_friction) / (cfg.kt * cfg.kb / cfg.rm + cfg.viscous_friction)


def test_dc_steady_state_and_time_constant():
    motor = Motor(DC)
    motor.command(50)
    tau = (DC_CFG.jm + DC_CFG.load_inertia) / (DC_CFG.kt * DC_CFG.kb / DC_CFG.rm + DC_CFG.viscous_friction)
    motor.advance(tau)
    assert motor.speed == pytest.approx(dc_steady(50) * (1 - math.exp(-1)), rel=EXACT)
    motor.advance(40 * tau)
    assert motor.speed == pytest.approx(dc_steady(50), rel=EXACT)
    # The NXTway-GS motor and the paper's calibration agree to about 1 % at power 50 and 9 V.
    print(f"\ndc {math.degrees(motor.speed):.1f} deg/s, calibration {math.degrees(calibrated(50)):.1f} deg/s")
    assert motor.speed == pytest.approx(calibrated(50), rel=0.02)


def test_dc_starts_turning_at_the_calibration_offset():
    assert dc_steady(0.4372) == pytest.approx(0.0, abs=1e-3)
    weak = Motor(robot(model="dc", battery_v=0.9))  # 1 % of 0.9 V is below the friction
    weak.command(1)
    weak.advance(1.0)
    assert weak.speed == 0.0 and weak.angle == 0.0


def test_dc_coast_stops_in_finite_time_and_stays_stopped():
    motor = Motor(DC)
    motor.command(60)
    motor.advance(1.0)
    motor.coast = True
    motor.command(0)
    profile = motor.profile(5.0)
    motor.advance(5.0)
    assert len(profile.segments) == 2  # decelerating, then at rest
    assert motor.speed == 0.0
    stopped = motor.angle
    motor.advance(1.0)
    assert motor.angle == stopped


def test_dc_reversal_is_exact_across_the_zero_crossing():
    one, many = Motor(DC), Motor(DC)
    for motor in (one, many):
        motor.command(60)
        motor.advance(0.5)
        motor.command(-60)
    profile = one.profile(0.5)
    one.advance(0.5)
    assert len(profile.segments) == 2  # braking through zero, then the other way
    for _ in range(500):
        many.advance(0.001)
    assert many.angle == pytest.approx(one.angle, rel=EXACT)
    assert one.speed == pytest.approx(-dc_steady(60), rel=EXACT)


def test_profile_is_what_advance_integrates():
    motor = Motor(PAPER_ROBOT)
    motor.command(35)
    preview = motor.profile(0.03)
    motor.advance(0.03)  # the direct path: the same arithmetic as the profile's, exactly
    assert motor.angle == preview.angle(0.03)
    assert motor.speed == preview.speed(0.03)
    for dt in (0.001, 0.7, 40 * TAU):  # in its transient, then settled, then braking at rest
        preview = motor.profile(dt)
        angle = motor.angle
        motor.advance(dt)
        assert (motor.angle, motor.speed) == (angle + preview.angle(dt), preview.speed(dt))
        motor.command(0 if dt > 0.5 else 35)
    assert SpeedProfile.constant(2.0, 1.0).angle(0.25) == 0.5


# ---- one wheel's own motor (RobotConfig.left_wheel / right_wheel) ----------------------------


def test_a_wheels_gain_scales_its_steady_speed_times_the_mismatch():
    wheel = dataclasses.replace(PAPER_ROBOT.left_wheel, gain=1.05)
    motor = Motor(PAPER_ROBOT, gain=0.98, wheel=wheel)
    motor.command(50)
    motor.advance(40 * TAU)
    assert motor.speed == pytest.approx(calibrated(50) * 0.98 * 1.05, rel=EXACT)


def test_a_wheels_time_scale_stretches_its_transient():
    slow = Motor(PAPER_ROBOT, wheel=dataclasses.replace(PAPER_ROBOT.left_wheel, time_scale=2.0))
    slow.command(70)
    slow.advance(0.1)
    assert slow.speed == pytest.approx(calibrated(70) * (1 - math.exp(-0.1 / (2 * TAU))), rel=EXACT)


def test_an_encoder_offset_moves_where_the_counts_tick():
    offset = Motor(PAPER_ROBOT, wheel=dataclasses.replace(PAPER_ROBOT.left_wheel, encoder_offset_deg=0.75))
    plain = Motor(PAPER_ROBOT)
    for motor in (offset, plain):
        motor.angle = math.radians(0.3)  # a third of a degree from the reset point
    assert (offset.encoder, plain.encoder) == (1, 0)  # 0.3 + 0.75 is past the first tick
    for motor in (offset, plain):
        motor.angle = math.radians(-0.3)
    assert (offset.encoder, plain.encoder) == (0, -1)


def test_the_drivetrain_gives_each_wheel_its_own_motor_and_the_others_the_nominal():
    robot = dataclasses.replace(PAPER_ROBOT, left_wheel=dataclasses.replace(PAPER_ROBOT.left_wheel, gain=0.9),
                                right_wheel=dataclasses.replace(PAPER_ROBOT.right_wheel, time_scale=3.0))
    motors = Drivetrain(robot).motors
    assert [m.gain for m in motors] == [1.0, 0.9, 1.0]  # A, B (left), C (right)
    assert [m.time_scale for m in motors] == [1.0, 1.0, 3.0]


def test_a_transient_whose_remaining_angle_underflows_is_settled_from_its_start() -> None:
    # a wall's slice of a long piece scales a fast motor's transient by exp(-750 or so): a
    # subnormal a whose |a| tau is 0.0 (the run ended in a math domain error, walls and DC motors)
    tail = Segment(0.25, 1.0, 3.0, 5e-324, 1e-3, 0.0)
    assert abs(tail.a) * tail.tau == 0.0
    assert tail.settles == 0.25
    assert Segment(0.25, 1.0, 3.0, 0.5 * SETTLED_RAD, 1.0, 0.0).settles == 0.25
    assert Segment(0.0, 1.0, 3.0, 2.0, 0.1, 0.0).settles == 0.1 * math.log(0.2 / SETTLED_RAD)


@pytest.mark.parametrize("config", [PAPER_ROBOT, robot(deadband=8.0, battery_v=7.9),
                                    dataclasses.replace(PAPER_ROBOT, power_offset=-0.5)],
                         ids=["paper", "deadband", "negative offset"])
def test_targets_at_many_powers_are_target_at_each_bit_for_bit(config):
    """The trace works out each snapshot's law with nxtemu.robot.motor.targets, numpy's doubles
    in the order Motor.target takes, for several motors at once (a column each, with their own
    gains and time scales): the same w_ss and tau at every power, over 100 (no saturation),
    negative, below the deadband and the offset, zero braking and coasting; whole powers as
    integers too."""
    motors = (Motor(config, gain=0.97, wheel=WheelConfig(gain=1.03, time_scale=1.1)), Motor(config),
              Motor(config, gain=1.02, wheel=WheelConfig(time_scale=0.9)))
    powers = [0, 0.3, 0.4372, 0.5, 1, 7, 7.99, 8, 8.01, 33.3, 50, 99.9, 100, 100.5, 250, 1100]
    powers += [-p for p in powers]
    whole = [p for p in powers if p == int(p)]
    for values, dtype in ((powers, float), (whole, np.int64)):
        table = np.array([values[i:] + values[:i] for i in range(len(motors))], dtype=dtype).T
        for coast in (False, True):
            w_ss, tau = targets(motors, table, np.full(table.shape, coast))
            for m, motor in enumerate(motors):
                expected = [motor.target(power, coast) for power in table[:, m].tolist()]
                assert w_ss[:, m].tolist() == [w for w, _ in expected], m
                assert tau[:, m].tolist() == [t for _, t in expected], m
                assert [math.copysign(1, w) for w in w_ss[:, m]] == [math.copysign(1, w) for w, _ in expected]
    other = Motor(dataclasses.replace(config, power_offset=config.power_offset + 1.0))
    with pytest.raises(ValueError, match="more than one config"):
        targets((motors[0], other), table[:, :2], np.zeros(table[:, :2].shape))
