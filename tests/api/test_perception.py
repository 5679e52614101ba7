"""Rendering, point clouds and the OctoMap through the API, read back by independent readers."""

import re
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

from porthos_testing import Server, wait_until
from readers import read_pcd, read_png

CLEAR_VIEW = {"shoulder_base": -1.2, "shoulder_pitch": 0.9, "elbow_pitch": 0.9}


@pytest.fixture(scope="module")
def table(binary, spec):
    """table_can, paused after moving the arm out of the Kinect's view; OctoMap driven by hand."""
    process = Server(binary, scene="table_can", rtf="max", extra=("--no-octomap",))
    client = process.client(spec)
    client.post("/v1/arm/joints", {"positions": CLEAR_VIEW})
    wait_until(lambda: abs(client.state()["joints"]["elbow_pitch"]["position"] - 0.9) < 0.01)
    client.pause()
    yield client
    client.close()
    assert process.stop() == 0


def test_rgb_render_is_a_valid_png(table):
    response = table.get("/v1/render?camera=kinect&kind=rgb&width=160&height=120")
    assert response.status == 200
    image = read_png(response.body)
    assert image.shape == (120, 160, 3)
    assert image.std() > 10  # a picture, not a blank
    assert float(response.headers["x-sim-time"]) > 0


def test_depth_png_is_millimetres_and_matches_geometry(table):
    response = table.get("/v1/render?camera=kinect&kind=depth&width=320&height=240&realism=false")
    assert response.headers["x-depth-units"] == "mm"
    depth = read_png(response.body)
    assert depth.shape == (240, 320)
    assert depth.dtype.kind in "iu"
    # The middle rows look about 45 degrees down from 0.945 m onto the table top (z = 0.38). Left
    # of the can, the depth along the optical axis of a pixel in row v is
    # (h - 0.38) / (sin(pitch) + y' cos(pitch)), y' = (v + 0.5 - cy) / fy, fovy = 44 degrees.
    fy = 120 / np.tan(np.radians(22))
    pitch = np.radians(45.1)
    rows = np.arange(100, 140)
    y = (rows + 0.5 - 120) / fy
    expected = (0.945 - 0.38) / (np.sin(pitch) + y * np.cos(pitch))
    patch = depth[100:140, 20:60] / 1000.0
    assert np.abs(patch - expected[:, None]).max() < 0.01


def test_kinect_realism_blanks_out_of_range_and_adds_noise(table):
    raw = read_png(table.get("/v1/render?kind=depth&width=160&height=120&realism=false").body)
    real = read_png(table.get("/v1/render?kind=depth&width=160&height=120").body)
    assert (raw > 0).all()               # the ideal sensor sees everything
    assert (real[raw < 500] == 0).all()  # below 0.5 m the Kinect gives nothing
    valid = (real > 0) & (raw > 0)
    assert valid.mean() > 0.5
    difference = np.abs(real[valid].astype(int) - raw[valid].astype(int))
    assert 0 < difference.mean() < 20    # millimetres of noise and quantisation


def test_overview_camera_takes_placement_parameters(table):
    a = read_png(table.get("/v1/render?camera=overview&width=200&height=150").body)
    b = read_png(table.get(
        "/v1/render?camera=overview&width=200&height=150&lookat=0.5,0,0.4&distance=1.5"
        "&azimuth=90&elevation=-60").body)
    assert a.shape == b.shape == (150, 200, 3)
    assert np.abs(a.astype(int) - b.astype(int)).mean() > 5


def test_pointcloud_in_world_frame_lies_on_the_table_and_floor(table):
    response = table.get("/v1/pointcloud?camera=kinect&frame=world&stride=4&realism=false")
    assert response.status == 200
    header, points = read_pcd(response.body)
    assert header["FIELDS"] == ["x", "y", "z"]
    assert int(response.headers["x-points"]) == len(points) > 5000
    z = points["z"]
    on_surfaces = (np.abs(z) < 0.01) | (np.abs(z - 0.38) < 0.01)
    on_can = (np.hypot(points["x"] - 0.48, points["y"]) < 0.04) & (z > 0.37) & (z < 0.51)
    on_arm = z > 0.3  # the lowered arm also shows at the edge of the image
    assert (on_surfaces | on_can | on_arm).mean() > 0.99
    assert on_can.sum() > 20


def test_pointcloud_camera_frame_and_rgb(table):
    response = table.get("/v1/pointcloud?frame=camera&stride=8&rgb=true&realism=false")
    header, points = read_pcd(response.body)
    assert header["FIELDS"] == ["x", "y", "z", "rgb"]
    assert (points["z"] > 0.3).all()  # in front of the camera
    assert header["VIEWPOINT"] == ["0", "0", "0", "1", "0", "0", "0"]
    colours = points["rgb"].view(np.uint32)
    assert len(np.unique(colours)) > 10


def test_octomap_integration_and_binary_file(table, tmp_path):
    table.post("/v1/octomap/reset")
    stats = table.post("/v1/octomap/integrate").json()
    assert stats["frames_integrated"] == 1
    assert stats["occupied_count"] > 1000
    assert stats["last_frame"]["points"] > 100000
    assert stats["resolution"] == 0.03
    again = table.post("/v1/octomap/integrate").json()
    assert again["frames_integrated"] == 2 and again["version"] > stats["version"]

    response = table.get("/v1/octomap")
    assert response.status == 200
    assert response.body.startswith(b"# Octomap OcTree binary file")
    path = tmp_path / "map.bt"
    path.write_bytes(response.body)
    # octomap-tools (Debian) reads it back: the same number of occupied voxels.
    out = subprocess.run(["bt2vrml", str(path)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    voxels = int(re.search(r"Finished writing (\d+) voxels", out.stdout).group(1))
    assert voxels == again["occupied_count"]


def test_octomap_full_format_compares_equal_to_itself(table, tmp_path):
    table.post("/v1/octomap/integrate")
    a = tmp_path / "a.ot"
    a.write_bytes(table.get("/v1/octomap?format=ot").body)
    out = subprocess.run(["compare_octrees", str(a), str(a)], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Error" not in out.stdout


def test_octomap_config_and_reset(table):
    config = table.put("/v1/octomap/config", {"resolution": 0.05, "prob_hit": 0.8}).json()
    assert config["resolution"] == 0.05 and config["prob_hit"] == 0.8
    stats = table.get("/v1/octomap/stats").json()
    assert stats["leaf_count"] == 0 and stats["resolution"] == 0.05  # a new resolution: a new map
    table.post("/v1/octomap/integrate")
    assert table.get("/v1/octomap/stats").json()["leaf_count"] > 0
    assert table.post("/v1/octomap/reset").json()["leaf_count"] == 0
    table.put("/v1/octomap/config", {"resolution": 0.03, "prob_hit": 0.7})


def test_kinect_config_round_trip(table):
    original = table.get("/v1/kinect/config").json()
    changed = table.put("/v1/kinect/config", {"max_range": 3.0, "seed": 9}).json()
    assert changed["max_range"] == 3.0 and changed["seed"] == 9
    table.put("/v1/kinect/config", {"max_range": original["max_range"],
                                    "seed": original["seed"]})


def test_live_octomap_fills_while_the_simulation_runs(binary, spec):
    process = Server(binary, scene="table_can", extra=("--octomap-rate", "5"))
    client = process.client(spec)
    wait_until(lambda: client.get("/v1/octomap/stats").json()["frames_integrated"] >= 3,
               timeout=20)
    stats = client.get("/v1/octomap/stats").json()
    assert stats["frames_integrated"] >= 3
    assert stats["occupied_count"] > 500
    client.close()
    assert process.stop() == 0


BAD = [
    ("/v1/render?camera=periscope", 422, "unknown_camera"),
    ("/v1/render?width=0", 422, "out_of_range"),
    ("/v1/render?width=-5", 422, "out_of_range"),
    ("/v1/render?height=100000", 422, "out_of_range"),
    ("/v1/render?width=wide", 400, "invalid_type"),
    ("/v1/render?kind=thermal", 422, "invalid_value"),
    ("/v1/render?lookat=1,2", 400, "invalid_type"),
    ("/v1/render?distance=-1&camera=overview", 422, "out_of_range"),
    ("/v1/render?zoom=2", 400, "unknown_parameter"),
    ("/v1/render?realism=maybe", 400, "invalid_type"),
    ("/v1/pointcloud?stride=0", 422, "out_of_range"),
    ("/v1/pointcloud?frame=map", 422, "invalid_value"),
    ("/v1/pointcloud?camera=overview", 422, "unknown_camera"),
    ("/v1/octomap?format=xml", 422, "invalid_value"),
]


@pytest.mark.parametrize("path,status,code", BAD, ids=[b[0] for b in BAD])
def test_bad_perception_queries(table, path, status, code):
    before = table.get("/v1/state").body
    response = table.get(path)
    assert response.status == status, response.body
    assert response.json()["error"]["code"] == code
    assert table.get("/v1/state").body == before


@pytest.mark.parametrize("body,status", [
    ({"resolution": 0}, 422), ({"prob_hit": 0.3}, 422), ({"rate_hz": 100}, 422),
    ({"clamping_min": 0.9, "clamping_max": 0.5}, 422), ({"enabled": "yes"}, 400),
    ({"voxel": 1}, 400)])
def test_bad_octomap_config(table, body, status):
    assert table.put("/v1/octomap/config", body).status == status


@pytest.mark.parametrize("body,status", [
    ({"min_range": 5.0}, 422), ({"max_range": -1}, 422), ({"seed": -3}, 422),
    ({"noise": 1}, 400)])
def test_bad_kinect_config(table, body, status):
    assert table.put("/v1/kinect/config", body).status == status


def test_snapshot_tool_writes_pngs(binary):
    snapshot = Path(binary).with_name("porthos-snapshot")
    with tempfile.TemporaryDirectory() as tmp:
        rgb = Path(tmp) / "overview.png"
        depth = Path(tmp) / "depth.png"
        for args, path in [(["--camera", "overview"], rgb),
                           (["--camera", "kinect", "--kind", "depth"], depth)]:
            out = subprocess.run([str(snapshot), "--scene", "table_can", "--joint",
                                  "shoulder_pitch=0.9", "--width", "160", "--height", "120",
                                  "--settle", "0.2", "--out", str(path), *args],
                                 capture_output=True, text=True, timeout=60)
            assert out.returncode == 0, out.stderr
        assert read_png(rgb.read_bytes()).shape == (120, 160, 3)
        assert read_png(depth.read_bytes()).shape == (120, 160)
        bad = subprocess.run([str(snapshot), "--scene", "table_can", "--camera", "nope",
                              "--out", str(rgb)], capture_output=True, text=True, timeout=60)
        assert bad.returncode == 1 and "unknown camera" in bad.stderr
