"""Rendering, point clouds and the OctoMap through the API, read back by independent readers."""

import math
import re
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

from porthos_testing import Server, wait_until
from readers import read_octomap_bt, read_octomap_ot, read_pcd, read_png

CLEAR_VIEW = {"shoulder_base": -1.2, "shoulder_pitch": 0.9, "elbow_pitch": 0.9}


@pytest.fixture(scope="module")
def table(binary, spec):
    """table_can, paused after moving the arm out of the Kinect's view; OctoMap driven by hand."""
    process = Server(binary, scene="table_can", rtf="max", extra=("--no-octomap",))
    client = process.client(spec)
    assert client.post("/v1/arm/joints", {"positions": CLEAR_VIEW}).status == 200
    assert wait_until(lambda: abs(client.state()["joints"]["elbow_pitch"]["position"] - 0.9) < 0.01)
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


def test_depth_previews_map_the_kinect_range_to_colours(table):
    query = "/v1/render?kind=depth&width=160&height=120"
    metric = read_png(table.get(query + "&realism=false").body) / 1000.0
    gray = table.get(query + "&realism=false&colormap=gray")
    assert gray.status == 200
    low, high = (float(v) for v in gray.headers["x-depth-range"].split(","))
    image = read_png(gray.body)
    assert image.shape == (120, 160, 3) and image.dtype == np.uint8
    assert (image[..., 0] == image[..., 1]).all() and (image[..., 1] == image[..., 2]).all()
    assert (low, high) == (0.5, 4.0)  # the Kinect's range, with its model off too
    expected = (0.125 + 0.875 * np.clip((metric - low) / (high - low), 0, 1)) * 255
    assert np.abs(image[..., 0] - expected).max() <= 1.5  # grey level = depth, near dark grey
    assert image.min() >= 31  # every pixel has a reading: none is black
    turbo = read_png(table.get(query + "&colormap=turbo").body)
    real = read_png(table.get(query).body)  # the Kinect's blanks are black in the preview
    assert (turbo[real == 0] == 0).all() and (turbo.sum(axis=2)[real > 0] > 0).all()
    near, far = np.unravel_index(np.argmin(np.where(real > 0, real, 1 << 16)), real.shape), \
        np.unravel_index(np.argmax(real), real.shape)
    assert turbo[near][2] > turbo[near][0] and turbo[far][0] > turbo[far][2]  # blue near, red far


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


def fresh_octomap(table, frames=2):
    """Empties the map and integrates `frames` Kinect frames of the (paused) state."""
    assert table.post("/v1/octomap/reset").json()["leaf_count"] == 0
    for _ in range(frames):
        stats = table.post("/v1/octomap/integrate")
        assert stats.status == 200, stats.body
    return stats.json()


def test_octomap_integration_counts_frames(table):
    stats = table.post("/v1/octomap/reset").json()
    assert stats["leaf_count"] == 0 and stats["occupied_count"] == 0
    stats = table.post("/v1/octomap/integrate").json()
    assert stats["frames_integrated"] == 1
    assert stats["occupied_count"] > 1000
    assert stats["last_frame"]["points"] > 100000
    assert stats["resolution"] == 0.03
    again = table.post("/v1/octomap/integrate").json()
    assert again["frames_integrated"] == 2 and again["version"] > stats["version"]
    assert table.get("/v1/octomap/stats").json()["version"] == again["version"]


def test_octomap_binary_file_has_the_counts_of_the_stats(table):
    """The .bt download, decoded by readers.read_octomap_bt, holds the tree the stats describe."""
    stats = fresh_octomap(table)
    response = table.get("/v1/octomap")
    assert response.status == 200
    assert int(response.headers["x-octomap-version"]) == stats["version"]
    tree = read_octomap_bt(response.body)
    assert tree.resolution == stats["resolution"] == 0.03
    assert tree.leaf_count == stats["leaf_count"]
    assert tree.occupied_count == stats["occupied_count"]
    assert (tree.sizes == 0.03).all()  # updates are at the finest level, nothing pruned


def test_octomap_occupied_voxels_are_the_floor_the_table_and_the_can(table):
    """Every occupied 3 cm voxel is one the scene's geometry explains (the Kinect's noise is
    millimetres at these ranges): the floor (z = 0), the table top (z = 0.38, in the voxel
    [0.36, 0.39]) and its near face (x = 0.325), or the can (radius 0.03 at (0.48, 0), up to
    z = 0.50). Above the table top nothing but the can is occupied."""
    fresh_octomap(table)
    tree = read_octomap_bt(table.get("/v1/octomap").body)
    x, y, z = tree.centers[tree.occupied].T
    floor = np.isclose(np.abs(z), 0.015)
    on_table = (x > 0.30) & (x < 1.08) & (np.abs(y) < 1.0)
    table_top = on_table & np.isclose(z, 0.375)
    near_face = np.isclose(x, 0.315) & (z < 0.39)
    can = (np.hypot(x - 0.48, y) < 0.06) & (z > 0.36) & (z < 0.51)
    explained = floor | table_top | near_face | can
    assert explained.all(), tree.centers[tree.occupied][~explained][:10]
    assert table_top.sum() > 300 and floor.sum() > 1000 and can.sum() > 10
    assert not ((z > 0.40) & ~can).any()


def test_octomap_full_format_matches_the_binary_one_and_octomaps_update(table):
    """The .ot download (log-odds per node, readers.read_octomap_ot) has the same leaves as the
    .bt, and its numbers are OctoMap's: after 2 frames each leaf holds a hits of
    logit(prob_hit) and b misses of logit(prob_miss), 1 <= a + b <= 2, within the clamping
    bounds, and each inner node the maximum of its children (updateInnerOccupancy)."""
    stats = fresh_octomap(table, frames=2)
    config = stats["config"]
    full = read_octomap_ot(table.get("/v1/octomap?format=ot").body)
    binary = read_octomap_bt(table.get("/v1/octomap").body)
    assert full.leaf_count == binary.leaf_count == stats["leaf_count"]
    assert np.array_equal(full.centers, binary.centers)
    assert np.array_equal(full.occupied, binary.occupied)
    logit = lambda p: math.log(p / (1 - p))  # noqa: E731
    hit, miss = logit(config["prob_hit"]), logit(config["prob_miss"])
    allowed = [a * hit + b * miss for a in range(3) for b in range(3) if 1 <= a + b <= 2]
    nearest = np.min(np.abs(full.log_odds[:, None] - np.array(allowed)[None, :]), axis=1)
    assert nearest.max() < 1e-4, sorted(set(np.round(full.log_odds, 4)))
    assert (full.log_odds >= logit(config["clamping_min"]) - 1e-6).all()
    assert (full.log_odds <= logit(config["clamping_max"]) + 1e-6).all()
    assert full.inner and all(abs(value - top) < 1e-6 for value, top in full.inner)


def test_octomap_binary_file_reads_back_in_octomap_tools(table, tmp_path):
    """octomap-tools (Debian) read the .bt too: the same number of occupied voxels."""
    stats = fresh_octomap(table, frames=1)
    path = tmp_path / "map.bt"
    path.write_bytes(table.get("/v1/octomap").body)
    out = subprocess.run(["bt2vrml", str(path)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    voxels = int(re.search(r"Finished writing (\d+) voxels", out.stdout).group(1))
    assert voxels == stats["occupied_count"]


def test_octomap_config_and_reset(table):
    try:
        config = table.put("/v1/octomap/config", {"resolution": 0.05, "prob_hit": 0.8}).json()
        assert config["resolution"] == 0.05 and config["prob_hit"] == 0.8
        stats = table.get("/v1/octomap/stats").json()
        assert stats["leaf_count"] == 0 and stats["resolution"] == 0.05  # a new resolution: a new map
        assert table.post("/v1/octomap/integrate").status == 200
        stats = table.get("/v1/octomap/stats").json()
        assert stats["leaf_count"] > 0
        assert read_octomap_bt(table.get("/v1/octomap").body).resolution == 0.05
        assert table.post("/v1/octomap/reset").json()["leaf_count"] == 0
    finally:
        assert table.put("/v1/octomap/config", {"resolution": 0.03, "prob_hit": 0.7}).status == 200


def test_kinect_config_round_trip(table):
    original = table.get("/v1/kinect/config").json()
    try:
        changed = table.put("/v1/kinect/config", {"max_range": 3.0, "seed": 9}).json()
        assert changed["max_range"] == 3.0 and changed["seed"] == 9
        assert table.get("/v1/kinect/config").json() == changed
    finally:
        assert table.put("/v1/kinect/config", {"max_range": original["max_range"],
                                               "seed": original["seed"]}).json() == original


def test_live_octomap_fills_while_the_simulation_runs(start_server):
    _, client = start_server(scene="table_can", extra=("--octomap-rate", "5"))

    def three_frames():
        stats = client.get("/v1/octomap/stats").json()
        return stats if stats["frames_integrated"] >= 3 else None
    stats = wait_until(three_frames, timeout=20)
    assert stats, "fewer than 3 frames integrated in 20 s at 5 Hz"
    assert stats["occupied_count"] > 500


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
    ("/v1/render?kind=depth&colormap=jet", 422, "invalid_value"),
    ("/v1/render?kind=rgb&colormap=gray", 422, "invalid_value"),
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


@pytest.mark.parametrize("body,status,code", [
    ({"resolution": 0}, 422, "out_of_range"), ({"prob_hit": 0.3}, 422, "out_of_range"),
    ({"rate_hz": 100}, 422, "out_of_range"),
    ({"clamping_min": 0.9, "clamping_max": 0.5}, 422, "out_of_range"),
    ({"enabled": "yes"}, 400, "invalid_type"), ({"voxel": 1}, 400, "unknown_field")])
def test_bad_octomap_config_is_refused_and_changes_nothing(table, body, status, code):
    before = table.get("/v1/octomap/config").json()
    stats = table.get("/v1/octomap/stats").json()
    response = table.put("/v1/octomap/config", body)
    assert response.status == status, response.body
    assert response.json()["error"]["code"] == code
    assert table.get("/v1/octomap/config").json() == before
    assert table.get("/v1/octomap/stats").json()["version"] == stats["version"]  # map kept


@pytest.mark.parametrize("body,status,code", [
    ({"min_range": 5.0}, 422, "out_of_range"), ({"max_range": -1}, 422, "out_of_range"),
    ({"seed": -3}, 422, "out_of_range"), ({"noise": 1}, 400, "invalid_type")])
def test_bad_kinect_config_is_refused_and_changes_nothing(table, body, status, code):
    before = table.get("/v1/kinect/config").json()
    response = table.put("/v1/kinect/config", body)
    assert response.status == status, response.body
    assert response.json()["error"]["code"] == code
    assert table.get("/v1/kinect/config").json() == before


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
