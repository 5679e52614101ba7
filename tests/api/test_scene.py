"""The planning scene: objects for the planners and the physics, attaching, MoveIt .scene import."""

import math

import numpy as np
import pytest

from porthos_testing import Server, wait_until
from readers import read_png

TUNNEL = """tunnel
* bottom_wall
1
box
0.6 0.04 0.6
0.65 -0.15 0.43
0 0 0 1
1 0 0 1
* top_wall
1
box
0.6 0.04 0.6
0.65 -0.15 1.22
0 0 0 1
0.392 0.392 0 1
* middle_wall
1
box
0.3 0.04 0.2
0.80 -0.15 0.83
0 0 0 1
0 0.392 0.392 1
.
"""

GRIPPER = [-0.5, -0.5, 0.5, -0.5]  # link7 fingers forward, opening vertically (x y z w)
OVERVIEW = ("/v1/render?camera=overview&width=160&height=120&lookat=0.45,0.2,0.4&distance=1.2"
            "&elevation=-40")


@pytest.fixture(scope="module")
def server_world(binary, spec):
    process = Server(binary, scene="table_can", rtf="max", extra=("--no-octomap",))
    client = process.client(spec)
    yield client
    client.close()
    assert process.stop() == 0


@pytest.fixture
def world(server_world):
    """Each test starts from the scene file's world: nothing held, no added objects, the robot
    and the can at home."""
    clear_world(server_world)
    yield server_world
    clear_world(server_world)


def clear_world(client):
    scene = client.get("/v1/scene").json()
    for held in scene["attached"]:
        assert client.post("/v1/scene/detach", {"object": held["object"]}).status == 200
    for name in added(client):
        assert client.delete(f"/v1/scene/objects/{name}").status == 200
    client.reset()


def names(client):
    return [o["name"] for o in client.get("/v1/scene").json()["objects"]]


def added(client):
    return [o["name"] for o in client.get("/v1/scene").json()["objects"] if o["source"] == "added"]


def scene_object(client, name):
    return next(o for o in client.get("/v1/scene").json()["objects"] if o["name"] == name)


class SceneSummary:
    """The scene, compared without the physics' jitter: names, kinds, shapes and held objects
    exactly, positions to the millimetre (the free can settles by micrometres)."""

    def __init__(self, client):
        scene = client.get("/v1/scene").json()
        self.objects = sorted((o["name"], o["source"], o["dynamic"], repr(o["shapes"]))
                              for o in scene["objects"])
        self.attached = scene["attached"]
        self.positions = {o["name"]: o["pose"]["position"] for o in scene["objects"]}

    def __eq__(self, other):
        return (self.objects, self.attached) == (other.objects, other.attached) and \
            self.positions.keys() == other.positions.keys() and \
            all(math.dist(p, other.positions[n]) < 1e-3 for n, p in self.positions.items())

    def __repr__(self):
        return f"SceneSummary({self.objects}, {self.attached}, {self.positions})"


def scene_summary(client):
    return SceneSummary(client)


def rotate(q, v):
    """v rotated by the unit quaternion q = [x, y, z, w]."""
    u = np.array(q[:3])
    w = q[3]
    v = np.array(v, dtype=float)
    return v + 2 * np.cross(u, np.cross(u, v) + w * v)


def test_scene_lists_the_scene_geometry(world):
    scene = world.get("/v1/scene").json()
    by_name = {o["name"]: o for o in scene["objects"]}
    assert {"floor", "table", "can"} <= set(by_name)
    assert by_name["can"]["dynamic"] is True and by_name["table"]["dynamic"] is False
    assert by_name["can"]["shapes"][0] == pytest.approx({"type": "cylinder", "radius": 0.03, "length": 0.12,
                                                         "position": [0, 0, 0], "orientation": [0, 0, 0, 1]})


BLOCK = {"name": "block", "shape": {"type": "box", "size": [0.08, 0.08, 0.08]},
         "pose": {"position": [0.45, 0.2, 0.6]}, "dynamic": True, "rgba": [0.1, 0.8, 0.2, 1]}


def add_block_and_let_it_land(world):
    response = world.post("/v1/scene/objects", BLOCK)
    assert response.status == 201, response.body
    assert "block" in names(world)

    last = []

    def resting():  # on the table and still (a slow, sanitized build lets it settle longer)
        position = scene_object(world, "block")["pose"]["position"]
        still = bool(last) and math.dist(position, last[-1]) < 2e-4
        last.append(position)
        return abs(position[2] - 0.42) < 0.005 and still
    assert wait_until(resting, timeout=10), scene_object(world, "block")


def test_added_object_falls_onto_the_table_and_is_seen(world):
    before = read_png(world.get(OVERVIEW).body)
    add_block_and_let_it_land(world)  # the physics: it falls onto the table top (z = 0.38)
    x, y, _ = scene_object(world, "block")["pose"]["position"]
    assert math.hypot(x - 0.45, y - 0.2) < 0.01
    after = read_png(world.get(OVERVIEW).body)
    assert abs(after.astype(int) - before.astype(int)).mean() > 0.5  # the camera sees it


def test_added_object_is_known_to_the_planners(world):
    """A configuration with the gripper inside the block: clear before the block exists, in
    collision with it (and refused as a plan goal) while it is there, clear again without it."""
    pose = {"position": [0.45, 0.2, 0.44], "orientation": GRIPPER, "frame": "world"}
    ik = world.post("/v1/ik", {"pose": pose, "check_collisions": False})
    assert ik.status == 200, ik.body
    inside = ik.json()["solutions"][0]
    objects = {"sources": "objects"}
    clear = world.post("/v1/collision/check", {"joints": inside, "collision": objects}).json()
    assert clear["valid"] is True, clear

    add_block_and_let_it_land(world)
    check = world.post("/v1/collision/check", {"joints": inside, "collision": objects}).json()
    assert check["valid"] is False
    assert any(c["b"] == "object:block" for c in check["contacts"]), check["contacts"]
    refused = world.post("/v1/plan", {"goal": {"joints": inside}, "collision": objects})
    assert refused.status == 422, refused.body
    assert refused.json()["error"]["code"] == "goal_in_collision"
    assert "block" in refused.json()["error"]["message"]

    assert world.delete("/v1/scene/objects/block").status == 200
    assert "block" not in names(world)
    again = world.post("/v1/collision/check", {"joints": inside, "collision": objects}).json()
    assert again["valid"] is True, again


def test_an_added_name_cannot_be_added_again(world):
    add_block_and_let_it_land(world)
    before = scene_summary(world)
    response = world.post("/v1/scene/objects", {"name": "block", "shape": {"type": "sphere", "radius": 0.1},
                                                "pose": {"position": [0, 0, 2]}})
    assert response.status == 409
    assert response.json()["error"]["code"] == "name_taken"
    assert scene_summary(world) == before


def open_the_gripper(client):
    assert client.post("/v1/gripper", {"command": "open"}).status == 200
    assert wait_until(lambda: client.state()["gripper"]["opening"] > 0.0335, timeout=10)


def test_attach_refuses_an_object_that_is_not_between_the_fingers(world):
    """No weld at a distance: 409 not_between_fingers with the distance, and nothing changes."""
    open_the_gripper(world)
    tcp = world.state()["gripper"]["tcp"]["position"]
    away = [tcp[0], tcp[1], tcp[2] + 0.1]  # 10 cm above the tool centre point, 9 cm from its face
    assert world.post("/v1/scene/objects", {"name": "cube", "shape": {"type": "box", "size": [0.02, 0.02, 0.02]},
                                            "pose": {"position": away}, "dynamic": False}).status == 201
    before = scene_summary(world)
    refused = world.post("/v1/scene/attach", {"object": "cube"})
    assert refused.status == 409, refused.body
    error = refused.json()["error"]
    assert error["code"] == "not_between_fingers"
    assert "0.090 m from the gripper's tool centre point" in error["message"], error
    assert scene_summary(world) == before
    assert world.state()["gripper"]["holding"] is None


def test_attach_moves_the_object_with_the_gripper_and_detach_drops_it(world):
    """A held object is welded to link7 at the pose it had when grasped: after the arm moves, it
    is exactly there (a few mm of weld compliance), not merely somewhere near the gripper."""
    open_the_gripper(world)
    start = world.state()["gripper"]["tcp"]["position"]  # between the open fingers
    assert world.post("/v1/scene/objects", {"name": "cube", "shape": {"type": "box", "size": [0.02, 0.02, 0.02]},
                                            "pose": {"position": start}, "dynamic": False}).status == 201
    link7 = world.state()["end_effector"]["pose"]
    response = world.post("/v1/scene/attach", {"object": "cube"})
    assert response.status == 200, response.body
    held = response.json()["attached"][0]
    assert held["object"] == "cube" and held["link"] == "link7"
    assert held["touch_links"] == ["link7", "claw1", "claw2"]
    assert "cube" not in names(world)  # part of the robot now
    offset = held["pose_in_link"]["position"]
    grasped = np.array(link7["position"]) + rotate(link7["orientation"], offset)
    assert np.linalg.norm(grasped - start) < 0.002  # pose_in_link is where it was

    assert world.post("/v1/arm/joints", {"positions": {"shoulder_pitch": 0.4}}).status == 200
    assert wait_until(lambda: abs(world.state()["joints"]["shoulder_pitch"]["position"] - 0.4) < 0.01
                      and abs(world.state()["joints"]["shoulder_pitch"]["velocity"]) < 0.01, timeout=10)
    again = world.post("/v1/scene/attach", {"object": "cube"})
    assert again.status == 409 and again.json()["error"]["code"] == "attached"
    link7 = world.state()["end_effector"]["pose"]
    scene = world.post("/v1/scene/detach", {"object": "cube"}).json()
    cube = next(o for o in scene["objects"] if o["name"] == "cube")
    expected = np.array(link7["position"]) + rotate(link7["orientation"], offset)
    assert np.linalg.norm(np.array(cube["pose"]["position"]) - expected) < 0.005
    assert math.dist(cube["pose"]["position"], start) > 0.05  # it went along with the arm
    refused = world.post("/v1/scene/detach", {"object": "cube"})
    assert refused.status == 409 and refused.json()["error"]["code"] == "not_attached"


@pytest.mark.parametrize("method,path,body,status,code", [
    ("POST", "/v1/scene/attach", {"object": "table"}, 422, "not_attachable"),  # fixed in the scene
    ("POST", "/v1/scene/attach", {"object": "ghost"}, 404, "unknown_object"),
    ("POST", "/v1/scene/attach", {"object": "can", "link": "tentacle"}, 422, "unknown_link"),
    ("POST", "/v1/scene/detach", {"object": "can"}, 409, "not_attached"),
    ("DELETE", "/v1/scene/objects/table", None, 422, "not_removable"),
    ("DELETE", "/v1/scene/objects/ghost", None, 404, "unknown_object"),
])
def test_attach_and_remove_refusals_change_nothing(world, method, path, body, status, code):
    before = scene_summary(world)
    response = world.request(method, path, body=body)
    assert response.status == status, response.body
    assert response.json()["error"]["code"] == code
    assert scene_summary(world) == before


def test_import_moveit_scene(world):
    response = world.request("POST", "/v1/scene/import", raw=TUNNEL, headers={"Content-Type": "text/plain"})
    assert response.status == 200, response.body
    assert set(added(world)) == {"bottom_wall", "top_wall", "middle_wall"}
    middle = scene_object(world, "middle_wall")
    # Without a pose line the object sits at the origin and its shape carries the pose.
    assert middle["pose"]["position"] == [0, 0, 0]
    assert middle["shapes"][0]["position"] == pytest.approx([0.80, -0.15, 0.83])
    assert middle["shapes"][0]["size"] == pytest.approx([0.3, 0.04, 0.2])
    exported = world.get("/v1/scene?format=scene").body.decode()
    assert "* middle_wall" in exported and exported.strip().endswith(".")
    # Importing again replaces the objects rather than failing.
    assert world.request("POST", "/v1/scene/import", raw=TUNNEL,
                         headers={"Content-Type": "text/plain"}).status == 200
    assert sorted(added(world)) == ["bottom_wall", "middle_wall", "top_wall"]


def test_scene_text_must_be_text_plain(world):
    before = scene_summary(world)
    refused = world.request("POST", "/v1/scene/import", raw=TUNNEL)  # sent as application/json
    assert refused.status == 415
    assert refused.json()["error"]["code"] == "unsupported_media_type"
    assert scene_summary(world) == before


# The newer MoveIt format: after "* name" the object's own pose (position, then x y z w), and
# the shapes' poses relative to it. This post is turned 90 degrees about z, its one box 1 m
# along the object's x: in the world the box stands at (2, 1), not at (3, 0).
POSED = """posed
* post
2 0 0.25
0 0 0.7071068 0.7071068
1
box
0.2 0.2 0.5
1 0 0
0 0 0 1
0.5 0.5 0.5 1
.
"""


def test_scene_file_with_an_object_pose_line(world):
    response = world.request("POST", "/v1/scene/import", raw=POSED,
                             headers={"Content-Type": "text/plain"})
    assert response.status == 200, response.body
    post = scene_object(world, "post")
    assert post["pose"]["position"] == pytest.approx([2, 0, 0.25], abs=1e-6)
    assert post["pose"]["orientation"] == pytest.approx([0, 0, 0.7071068, 0.7071068], abs=1e-6)
    assert post["shapes"][0]["position"] == pytest.approx([1, 0, 0], abs=1e-6)
    # The box is where the two poses put it: the base planner refuses a goal on it...
    goal = {"group": "base", "goal": {"pose2d": {"x": 2.0, "y": 1.0, "theta": 0}}}
    refused = world.post("/v1/plan", goal)
    assert refused.status == 422, refused.body
    assert refused.json()["error"]["code"] == "goal_in_collision"
    # ...and the place it would be if the object's rotation were ignored is free.
    free = world.post("/v1/plan", {**goal, "goal": {"pose2d": {"x": 3.0, "y": 0.0, "theta": 0}},
                                   "timeout": 1})
    assert free.status == 202, free.body
    assert world.delete(f"/v1/jobs/{free.json()['id']}").status in (202, 409)
    # The export writes the pose line back.
    exported = world.get("/v1/scene?format=scene").body.decode()
    lines = exported.splitlines()
    at = lines.index("* post")
    assert [float(v) for v in lines[at + 1].split()] == pytest.approx([2, 0, 0.25], abs=1e-6)


@pytest.mark.parametrize("text,line", [
    ("tunnel\n* wall\n1\nbox\n0.6 0.04\n0 0 0\n0 0 0 1\n1 0 0 1\n.\n", 5),
    ("tunnel\n* wall\n1\ncone\n0.1 0.2\n0 0 0\n0 0 0 1\n1 0 0 1\n.\n", 4),
    ("tunnel\nwall\n", 2),
    ("tunnel\n* wall\n1\nbox\n0.6 0.04 0.6\n0 0 0\n0 0 0 0\n1 0 0 1\n.\n", 7),
    ("tunnel\n* wall\n1\nbox\n0.6 0.04 0.6\n0 0 0\n", 6),
])
def test_malformed_scene_text_names_the_line(world, text, line):
    before = scene_summary(world)
    response = world.request("POST", "/v1/scene/import", raw=text,
                             headers={"Content-Type": "text/plain"})
    assert response.status == 400
    error = response.json()["error"]
    assert error["code"] == "malformed_scene"
    assert f"line {line}:" in error["message"], error["message"]
    assert scene_summary(world) == before


@pytest.mark.parametrize("body,status,code", [
    ({"name": "x y", "shape": {"type": "box", "size": [1, 1, 1]}, "pose": {"position": [0, 0, 1]}}, 422,
     "invalid_name"),
    ({"name": "x", "shape": {"type": "cone", "radius": 1}, "pose": {"position": [0, 0, 1]}}, 422,
     "invalid_value"),
    ({"name": "x", "shape": {"type": "box", "size": [1, -1, 1]}, "pose": {"position": [0, 0, 1]}}, 422,
     "out_of_range"),
    ({"name": "x", "shape": {"type": "box", "size": [1, 1, 1]}}, 400, "missing_field"),
    ({"name": "x", "pose": {"position": [0, 0, 1]}}, 400, "invalid_request"),
    ({"name": "table", "shape": {"type": "sphere", "radius": 0.1}, "pose": {"position": [0, 0, 3]}}, 409,
     "name_taken"),
])
def test_bad_objects_are_refused_and_change_nothing(world, body, status, code):
    before = scene_summary(world)
    response = world.post("/v1/scene/objects", body)
    assert response.status == status, response.body
    assert response.json()["error"]["code"] == code
    assert scene_summary(world) == before
