"""The planning scene: objects for the planners and the physics, attaching, MoveIt .scene import."""

import math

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


@pytest.fixture(scope="module")
def world(binary, spec):
    process = Server(binary, scene="table_can", rtf="max", extra=("--no-octomap",))
    client = process.client(spec)
    yield client
    client.close()
    assert process.stop() == 0


def names(client):
    return [o["name"] for o in client.get("/v1/scene").json()["objects"]]


def test_scene_lists_the_scene_geometry(world):
    scene = world.get("/v1/scene").json()
    by_name = {o["name"]: o for o in scene["objects"]}
    assert {"floor", "table", "can"} <= set(by_name)
    assert by_name["can"]["dynamic"] is True and by_name["table"]["dynamic"] is False
    assert by_name["can"]["shapes"][0] == pytest.approx({"type": "cylinder", "radius": 0.03, "length": 0.12,
                                                         "position": [0, 0, 0], "orientation": [0, 0, 0, 1]})


def test_added_object_is_physical_and_seen(world):
    before = read_png(world.get("/v1/render?camera=overview&width=160&height=120&lookat=0.6,0.3,0.4"
                                "&distance=1.2&elevation=-40").body)
    response = world.post("/v1/scene/objects", {
        "name": "block", "shape": {"type": "box", "size": [0.08, 0.08, 0.08]},
        "pose": {"position": [0.6, 0.3, 0.6]}, "dynamic": True, "rgba": [0.1, 0.8, 0.2, 1]})
    assert response.status == 201
    assert "block" in names(world)
    # It falls onto the table (physics), and the camera sees it.
    def resting():
        block = next(o for o in world.get("/v1/scene").json()["objects"] if o["name"] == "block")
        return abs(block["pose"]["position"][2] - 0.42) < 0.005
    assert wait_until(resting, timeout=10)
    after = read_png(world.get("/v1/render?camera=overview&width=160&height=120&lookat=0.6,0.3,0.4"
                               "&distance=1.2&elevation=-40").body)
    assert abs(after.astype(int) - before.astype(int)).mean() > 0.5
    # The planners know it too.
    check = world.post("/v1/collision/check", {"collision": {"sources": "objects"}}).json()
    assert check["valid"] is True
    assert world.post("/v1/scene/objects", {"name": "block", "shape": {"type": "sphere", "radius": 0.1},
                                            "pose": {"position": [0, 0, 2]}}).status == 409
    assert world.delete("/v1/scene/objects/block").status == 200
    assert "block" not in names(world)


def test_attach_moves_the_object_with_the_gripper_and_detach_drops_it(world):
    world.post("/v1/scene/objects", {"name": "cube", "shape": {"type": "box", "size": [0.02, 0.02, 0.02]},
                                     "pose": {"position": [0.17, 0.0, 0.95]}, "dynamic": False})
    scene = world.post("/v1/scene/attach", {"object": "cube"}).json()
    assert scene["attached"][0]["object"] == "cube"
    assert scene["attached"][0]["touch_links"] == ["link7", "claw1", "claw2"]
    assert "cube" not in names(world)  # part of the robot now
    world.post("/v1/arm/joints", {"positions": {"shoulder_pitch": 0.4}})
    wait_until(lambda: abs(world.state()["joints"]["shoulder_pitch"]["position"] - 0.4) < 0.01)
    assert world.post("/v1/scene/attach", {"object": "cube"}).status == 409
    scene = world.post("/v1/scene/detach", {"object": "cube"}).json()
    cube = next(o for o in scene["objects"] if o["name"] == "cube")
    ee = world.state()["end_effector"]["pose"]["position"]
    assert math.dist(cube["pose"]["position"], ee) < 0.2  # it went along with the arm
    assert math.dist(cube["pose"]["position"], [0.17, 0.0, 0.95]) > 0.05
    assert world.post("/v1/scene/detach", {"object": "cube"}).status == 409
    world.delete("/v1/scene/objects/cube")
    world.post("/v1/arm/joints", {"positions": {"shoulder_pitch": 0.0}})


def test_attach_refusals(world):
    assert world.post("/v1/scene/attach", {"object": "table"}).status == 422  # fixed in the scene
    assert world.post("/v1/scene/attach", {"object": "ghost"}).status == 404
    assert world.post("/v1/scene/attach", {"object": "can", "link": "tentacle"}).status == 422
    assert world.delete("/v1/scene/objects/table").status == 422
    assert world.delete("/v1/scene/objects/ghost").status == 404


def test_import_moveit_scene(world):
    response = world.request("POST", "/v1/scene/import", raw=TUNNEL, headers={"Content-Type": "text/plain"})
    assert response.status == 200, response.body
    assert {"bottom_wall", "top_wall", "middle_wall"} <= set(names(world))
    exported = world.get("/v1/scene?format=scene").body.decode()
    assert "* middle_wall" in exported and exported.strip().endswith(".")
    # Importing again replaces the objects rather than failing.
    assert world.request("POST", "/v1/scene/import", raw=TUNNEL,
                         headers={"Content-Type": "text/plain"}).status == 200
    # The .scene text is text/plain (or MoveIt's own type), never read as JSON.
    refused = world.request("POST", "/v1/scene/import", raw=TUNNEL)
    assert refused.status == 415
    assert refused.json()["error"]["code"] == "unsupported_media_type"
    for name in ("bottom_wall", "top_wall", "middle_wall"):
        assert world.delete(f"/v1/scene/objects/{name}").status == 200


@pytest.mark.parametrize("text,line", [
    ("tunnel\n* wall\n1\nbox\n0.6 0.04\n0 0 0\n0 0 0 1\n1 0 0 1\n.\n", 5),
    ("tunnel\n* wall\n1\ncone\n0.1 0.2\n0 0 0\n0 0 0 1\n1 0 0 1\n.\n", 4),
    ("tunnel\nwall\n", 2),
    ("tunnel\n* wall\n1\nbox\n0.6 0.04 0.6\n0 0 0\n0 0 0 0\n1 0 0 1\n.\n", 7),
    ("tunnel\n* wall\n1\nbox\n0.6 0.04 0.6\n0 0 0\n", 6),
])
def test_malformed_scene_text_names_the_line(world, text, line):
    before = names(world)
    response = world.request("POST", "/v1/scene/import", raw=text,
                             headers={"Content-Type": "text/plain"})
    assert response.status == 400
    error = response.json()["error"]
    assert error["code"] == "malformed_scene"
    assert f"line {line}:" in error["message"], error["message"]
    assert names(world) == before


@pytest.mark.parametrize("body,status", [
    ({"name": "x y", "shape": {"type": "box", "size": [1, 1, 1]}, "pose": {"position": [0, 0, 1]}}, 422),
    ({"name": "x", "shape": {"type": "cone", "radius": 1}, "pose": {"position": [0, 0, 1]}}, 422),
    ({"name": "x", "shape": {"type": "box", "size": [1, -1, 1]}, "pose": {"position": [0, 0, 1]}}, 422),
    ({"name": "x", "shape": {"type": "box", "size": [1, 1, 1]}}, 400),
    ({"name": "x", "pose": {"position": [0, 0, 1]}}, 400),
    ({"name": "table", "shape": {"type": "sphere", "radius": 0.1}, "pose": {"position": [0, 0, 3]}}, 409),
])
def test_bad_objects(world, body, status):
    assert world.post("/v1/scene/objects", body).status == status
