"""Commands reach the simulation: base velocity (duration, watchdog, limits, ramps), odometry,
arm joints (tracking), gripper.

Behaviour that depends only on simulated time is measured on a paused server, stepped by hand:
the steps are bit-for-bit reproducible, so the bounds can be tight and no wall clock is read."""

import math
import time

import pytest

from porthos_testing import Server, wait_until

ARM_JOINTS = ("shoulder_base", "shoulder_pitch", "shoulder_yaw", "elbow_pitch", "wrist_roll",
              "wrist_yaw", "wrist_pitch")


@pytest.fixture(scope="module")
def stepped(binary, spec):
    """A paused server on the empty scene (no OctoMap: nothing but the steps asked for runs)."""
    process = Server(binary, rtf="max", extra=("--paused", "--no-octomap"))
    client = process.client(spec)
    yield client
    client.close()
    assert process.stop() == 0


@pytest.fixture
def paused(stepped):
    """The paused server, reset to home with the default controller configuration."""
    assert stepped.put("/v1/control", {"arm_mode": "feedforward", "odometry_heading": "gyro",
                                       "watchdog_timeout": 0.5}).status == 200
    stepped.reset()
    assert stepped.state()["paused"] is True
    return stepped


def angle_difference(a, b):
    return (a - b + math.pi) % (2 * math.pi) - math.pi


def test_state_has_the_contract_fields(client):
    client.reset()
    state = client.state()
    assert set(state["joints"]) == {*ARM_JOINTS, "claw_right", "claw_left"}
    pose = state["end_effector"]["pose"]
    assert abs(pose["position"][2] - 0.796) < 0.005  # link7 above the arm with q = 0
    assert abs(math.hypot(*pose["orientation"]) - 1.0) < 1e-9


def test_simulation_runs_in_real_time(client):
    """At --rtf 1 simulated time advances at the wall clock's pace. Measured over 2 s: the
    request latency (milliseconds) costs < 1 %; the lower bound of 0.8 leaves room for a loaded
    2-core machine (the empty scene steps at > 8x real time on one core, so losing a fifth of the
    pace means the sim thread was starved, not slow); the upper bound says pacing holds it back."""
    wall0 = time.monotonic()
    sim0 = client.state()["sim_time"]
    time.sleep(2.0)  # the measurement interval, not a synchronisation
    state = client.state()
    wall1 = time.monotonic()
    measured = (state["sim_time"] - sim0) / (wall1 - wall0)
    assert 0.8 <= measured <= 1.05, measured
    # The server's own figure (over its last second) agrees.
    assert 0.8 <= state["real_time_factor"] <= 1.1, state["real_time_factor"]
    assert state["rtf"] == 1


def test_velocity_with_duration_moves_then_stops(client):
    client.reset()
    response = client.post("/v1/base/velocity", {"v": 0.4, "omega": 0.0, "duration": 1.0})
    assert response.status == 200
    body = response.json()
    assert body["has_duration"] is True
    end = body["expires_at"]
    assert wait_until(lambda: client.state()["sim_time"] > end + 1.0, timeout=10)
    state = client.state()
    assert abs(state["base"]["pose"]["x"] - 0.4) < 0.02
    assert abs(state["base"]["twist"]["v"]) < 1e-3
    assert state["base"]["command"]["last_stop"] == "duration"
    assert abs(state["base"]["odometry"]["x"] - state["base"]["pose"]["x"]) < 0.01


def test_watchdog_stops_the_base_after_half_a_second(paused):
    """A command without duration lasts watchdog_timeout = 0.5 s of simulated time. At 0.3 m/s
    with the 1 m/s^2 ramps the base covers 0.045 m speeding up (0.3 s), 0.06 m cruising (0.2 s)
    and 0.045 m braking: 0.15 m. A watchdog of 0.4 s or 0.6 s would give 0.12 m or 0.18 m."""
    t0 = paused.state()["sim_time"]
    reply = paused.post("/v1/base/velocity", {"v": 0.3, "omega": 0.0}).json()
    assert reply["has_duration"] is False
    assert reply["expires_at"] == pytest.approx(t0 + 0.5, abs=1e-9)
    paused.step(240)  # 0.48 s: still driving
    command = paused.state()["base"]["command"]
    assert command["active"] is True and command["last_stop"] == ""
    paused.step(20)  # 0.52 s: stopped by the watchdog
    command = paused.state()["base"]["command"]
    assert command["active"] is False and command["last_stop"] == "watchdog"
    paused.step(500)  # braked to a stop
    base = paused.state()["base"]
    assert abs(base["twist"]["v"]) < 1e-3
    assert 0.135 < base["pose"]["x"] < 0.175, base["pose"]


def test_watchdog_does_not_fire_while_paused(client):
    """The watchdog counts simulated time: a paused simulation keeps its command however long
    the wall clock runs, and the command still ends 0.5 s of simulated time after it came."""
    client.reset()
    client.pause()
    try:
        before = client.state()
        assert client.post("/v1/base/velocity", {"v": 0.3, "omega": 0.0}).status == 200
        time.sleep(1.0)  # twice the watchdog's timeout in wall time: the point of the test
        state = client.state()
        assert state["sim_time"] == before["sim_time"]
        assert state["base"]["command"]["active"] is True
        assert state["base"]["command"]["last_stop"] == ""
        client.step(200)  # 0.4 s simulated: still going
        assert client.state()["base"]["command"]["active"] is True
        client.step(100)  # 0.6 s simulated: stopped
        command = client.state()["base"]["command"]
        assert command["active"] is False and command["last_stop"] == "watchdog"
    finally:
        assert client.post("/v1/sim/resume").status == 200


def test_robot_reports_the_drive_limits(paused):
    limits = paused.get("/v1/robot").json()["base"]["limits"]
    assert limits == {"v": 1.0, "omega": 2.0, "linear_acceleration": 1.0,
                      "angular_acceleration": 3.0}


@pytest.mark.parametrize("v,omega", [(1.0, 0.0), (-1.0, 0.0), (0.0, 2.0), (0.0, -2.0),
                                     (1.0, -2.0)])
def test_commands_at_the_speed_limits_are_accepted(paused, v, omega):
    response = paused.post("/v1/base/velocity", {"v": v, "omega": omega, "duration": 0.1})
    assert response.status == 200, response.body
    command = paused.state()["base"]["command"]
    assert (command["v"], command["omega"], command["active"]) == (v, omega, True)


@pytest.mark.parametrize("v,omega", [(1.001, 0.0), (-1.001, 0.0), (0.0, 2.001), (0.0, -2.001),
                                     (1.5, 0.0), (0.0, 3.0)])
def test_commands_just_above_the_speed_limits_are_422(paused, v, omega):
    before = paused.get("/v1/state").body
    response = paused.post("/v1/base/velocity", {"v": v, "omega": omega, "duration": 0.1})
    assert response.status == 422, response.body
    assert response.json()["error"]["code"] == "out_of_range"
    assert paused.get("/v1/state").body == before


def ramp_samples(client, body, steps=25, count=24):
    """Sends a command, then samples (t, reference, measured) every `steps` steps."""
    t0 = client.state()["sim_time"]
    assert client.post("/v1/base/velocity", body).status == 200
    samples = []
    for _ in range(count):
        client.step(steps)
        state = client.state()
        samples.append((state["sim_time"] - t0, state["base"]["command"]["reference"],
                        state["base"]["twist"]))
    return samples


def test_linear_speed_is_ramped_at_1_m_per_s2(paused):
    """v = 1 m/s from rest: the reference rises at 1 m/s^2 and the base follows it."""
    samples = ramp_samples(paused, {"v": 1.0, "omega": 0.0, "duration": 3.0}, steps=50)
    for t, reference, _ in samples:
        assert reference["v"] == pytest.approx(min(t, 1.0), abs=1e-6)
    measured = {round(t, 3): twist["v"] for t, _, twist in samples}
    slope = (measured[0.8] - measured[0.2]) / 0.6
    assert 0.9 < slope < 1.1, measured
    assert 0.45 < measured[0.5] < 0.55
    assert abs(measured[1.5] - 1.0) < 0.03  # at the commanded speed once the ramp is over


def test_turn_rate_is_ramped_at_3_rad_per_s2(paused):
    """omega = 2 rad/s from rest: the reference rises at 3 rad/s^2 (2 rad/s after 0.67 s); the
    measured yaw rate follows within the slip adaptation's transient."""
    samples = ramp_samples(paused, {"v": 0.0, "omega": 2.0, "duration": 3.0}, steps=50, count=12)
    for t, reference, _ in samples:
        assert reference["omega"] == pytest.approx(min(3.0 * t, 2.0), abs=1e-6)
    measured = {round(t, 3): twist["omega"] for t, _, twist in samples}
    slope = (measured[0.6] - measured[0.2]) / 0.4
    assert 2.5 < slope < 3.5, measured
    assert 0.9 * 2.0 < measured[1.2] < 1.2 * 2.0


@pytest.mark.parametrize("v,omega", [(0.3, 0.8), (0.0, 1.0), (0.2, -0.5)])
def test_slip_compensation_makes_the_twist_follow_the_command_within_2_percent(paused, v, omega):
    """README: skid steering turns the base ~1.9x less than the kinematics say; the adaptive slip
    factor makes the measured twist follow the command within 2%. Measured as the mean over
    2 s of steady driving (after 2 s of ramp and adaptation): single samples judder by ~10%."""
    assert paused.post("/v1/base/velocity", {"v": v, "omega": omega, "duration": 5}).status == 200
    paused.step(1000)
    samples = []
    for _ in range(20):  # 2 s, every 0.1 s
        paused.step(50)
        samples.append(paused.state()["base"]["twist"])
    mean_v = sum(s["v"] for s in samples) / len(samples)
    mean_omega = sum(s["omega"] for s in samples) / len(samples)
    assert abs(mean_v - v) <= 0.02 * max(abs(v), 0.25), mean_v  # 5 mm/s when turning in place
    assert abs(mean_omega - omega) <= 0.02 * abs(omega), mean_omega
    slip = paused.state()["base"]["slip_factor"]["omega"]
    assert 1.7 < slip < 2.1  # it learnt the ~1.9x


def drive_an_arc(client, heading_source):
    assert client.put("/v1/control", {"odometry_heading": heading_source}).json()[
        "odometry_heading"] == heading_source
    client.reset()
    assert client.post("/v1/base/velocity",
                       {"v": 0.3, "omega": 0.8, "duration": 1.0}).status == 200
    client.step(1000)  # 2 s: the arc and the stop
    base = client.state()["base"]
    assert base["odometry"]["heading_source"] == heading_source
    assert base["pose"]["theta"] > 0.5  # it did turn
    return base


def test_gyro_odometry_heading_follows_the_ground_truth_while_turning(paused):
    """Skid steering turns the base about 1.9x less than the wheel kinematics say; the gyro's
    heading does not care. After an arc of about 0.7 rad the gyro heading is within 10 mrad."""
    base = drive_an_arc(paused, "gyro")
    error = angle_difference(base["odometry"]["theta"], base["pose"]["theta"])
    assert abs(error) < 0.01, base


def test_wheel_odometry_heading_overestimates_the_turn(paused):
    """The same arc with the heading from the wheels: the wheels turned ~1.9x what the base did
    (slip compensation spins them that much faster), so the heading is off by a lot."""
    base = drive_an_arc(paused, "wheels")
    ratio = base["odometry"]["theta"] / base["pose"]["theta"]
    assert 1.5 < ratio < 2.5, base
    assert abs(angle_difference(base["odometry"]["theta"], base["pose"]["theta"])) > 0.3


def test_arm_joint_reaches_target(client):
    client.reset()
    assert client.post("/v1/arm/joints", {"positions": {"elbow_pitch": 0.5}}).status == 200
    assert wait_until(lambda: abs(client.state()["joints"]["elbow_pitch"]["position"] - 0.5)
                      < 0.02, timeout=10)
    joint = client.state()["joints"]["elbow_pitch"]
    assert joint["target"] == 0.5
    assert abs(joint["position"] - 0.5) < 0.02


def peak_tracking_error(client, joint, target=1.0, steps=5, count=300):
    """Moves `joint` to `target` and samples every `steps` steps; returns the largest
    |reference - position| of any arm joint, and the joint's peak and final positions."""
    assert client.post("/v1/arm/joints", {"positions": {joint: target}}).status == 200
    worst = 0.0
    peak = 0.0
    for _ in range(count):
        client.step(steps)
        joints = client.state()["joints"]
        worst = max(worst, max(abs(joints[n]["reference"] - joints[n]["position"])
                               for n in ARM_JOINTS))
        peak = max(peak, joints[joint]["position"])
    return worst, peak, joints[joint]["position"]


@pytest.mark.parametrize("joint", ["shoulder_pitch", "elbow_pitch", "shoulder_base"])
def test_feedforward_tracks_a_1_rad_move_within_about_5_mrad(paused, joint):
    """README: feedforward mode has ~5 mrad peak tracking error on a 1 rad move (measured
    3.7-3.9 mrad for these joints); 7.5 mrad allows for "about". 3 s covers the move."""
    worst, peak, final = peak_tracking_error(paused, joint)
    assert worst < 0.0075, worst
    assert peak < 1.0 + 0.0075
    assert abs(final - 1.0) < 0.002


def test_the_thesis_pids_alone_track_the_same_move_far_worse(paused):
    """The contrast that shows the bound above measures the feedforward: without it
    (arm_mode thesis) shoulder_pitch overshoots by about a tenth of a radian (README: ~0.13)."""
    assert paused.put("/v1/control", {"arm_mode": "thesis"}).status == 200
    worst, peak, _ = peak_tracking_error(paused, "shoulder_pitch")
    assert worst > 0.05
    assert 0.08 < peak - 1.0 < 0.2, peak


def test_gripper_open_and_opening(client):
    client.reset()
    response = client.post("/v1/gripper", {"command": "open"})
    assert response.status == 200
    assert abs(response.json()["target_opening"] - 0.034) < 1e-9
    assert wait_until(lambda: client.state()["gripper"]["opening"] > 0.032, timeout=10)
    assert client.post("/v1/gripper", {"opening": 0.01}).status == 200
    assert wait_until(lambda: abs(client.state()["gripper"]["opening"] - 0.01) < 0.002,
                      timeout=10)


def test_control_mode_can_be_switched(client):
    try:
        response = client.put("/v1/control", {"arm_mode": "thesis"})
        assert response.status == 200
        assert response.json()["arm_mode"] == "thesis"
        assert client.get("/v1/control").json()["arm_mode"] == "thesis"
    finally:
        assert client.put("/v1/control", {"arm_mode": "feedforward"}).json()["arm_mode"] == \
            "feedforward"
