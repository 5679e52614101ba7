"""Frames and contacts in the state: the end effector and the gripper's tcp in the world and in
the base frame, the tcp's offset as GET /v1/robot gives it, and the base pushing into a table."""

import numpy as np
import pytest

from porthos_testing import Server, wait_until


def rotation(q):
    """x y z w -> 3x3."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def in_base(state, pose):
    """A world pose in base_link's frame, from the planar base pose (the base stays level)."""
    b = state["base"]["pose"]
    c, s = np.cos(b["theta"]), np.sin(b["theta"])
    yaw = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    origin = np.array([b["x"], b["y"], state["base"]["height"]])
    return yaw.T @ (np.array(pose["position"]) - origin), yaw.T @ rotation(pose["orientation"])


@pytest.fixture(scope="module")
def table(binary, spec):
    process = Server(binary, scene="table_can", rtf="max", extra=("--no-octomap",))
    client = process.client(spec)
    yield client
    client.close()
    assert process.stop() == 0, process.stderr_text()


def test_poses_come_in_the_world_and_the_base_frame(table):
    # Turn and drive first, so the two frames differ.
    assert table.post("/v1/base/velocity", {"v": -0.2, "omega": 0.6, "duration": 1.5}).status == 200
    assert wait_until(lambda: not table.state()["base"]["command"]["active"], timeout=30)
    state = table.state()
    assert abs(state["base"]["pose"]["theta"]) > 0.3
    for pose, local in ((state["end_effector"]["pose"], state["end_effector"]["pose_base"]),
                        (state["gripper"]["tcp"], state["gripper"]["tcp"]["pose_base"])):
        assert pose["frame"] == "world" and local["frame"] == "base"
        position, orientation = in_base(state, pose)
        assert np.allclose(local["position"], position, atol=0.003)  # the base tilts a little
        assert np.allclose(rotation(local["orientation"]), orientation, atol=0.01)
        assert not np.allclose(local["position"], pose["position"], atol=0.05)


def test_the_tcp_is_the_offset_robot_gives_on_link7(table):
    tcp = table.get("/v1/robot").json()["gripper"]["tcp"]
    assert tcp["site"] == "gripper_tcp" and tcp["link"] == "link7"
    assert 0.06 < np.linalg.norm(tcp["position"]) < 0.08  # about 7 cm ahead of link7
    state = table.state()
    link7 = state["end_effector"]["pose"]
    expected = np.array(link7["position"]) + rotation(link7["orientation"]) @ np.array(tcp["position"])
    assert np.allclose(state["gripper"]["tcp"]["position"], expected, atol=1e-6)
    assert np.allclose(rotation(state["gripper"]["tcp"]["orientation"]),
                       rotation(link7["orientation"]) @ rotation(tcp["orientation"]), atol=1e-6)


def test_the_state_says_when_the_base_pushes_into_the_table(table):
    assert table.post("/v1/sim/reset").status == 200
    assert table.state()["contacts"] == []  # wheels on the floor do not count
    assert table.post("/v1/base/velocity", {"v": 0.3, "omega": 0.0, "duration": 2.0}).status == 200
    # The contact as the state that first reported it says it (a later state may have the base
    # bounced off the table for a moment).
    contact = wait_until(lambda: next((c for c in table.state()["contacts"] if c["with"] == "table"),
                                      None), timeout=30)
    assert contact, "the base never touched the table"
    assert contact["link"] == "base_link" and contact["force"] > 1.0
    assert table.state()["base"]["pose"]["x"] < 0.1  # the table stopped it
