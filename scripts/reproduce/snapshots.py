"""Headless snapshots of every scene in mjcf/scenes from the overview camera (porthos-snapshot:
OSMesa, no server, no display)."""

from common import BIN, REPO, run

# Overview camera per scene (lookat, distance, azimuth, elevation); others use the defaults.
VIEWS = {
    "empty": ["--distance", "2.5"],
    "cylinder": ["--lookat", "0.9,0.3,0.2", "--distance", "4", "--azimuth", "210",
                 "--elevation", "-40"],
    "narrow_passage": ["--lookat", "10,10,0", "--distance", "28", "--elevation", "-60"],
    "table_can": ["--lookat", "0.5,0,0.4", "--distance", "2", "--azimuth", "150",
                  "--elevation", "-30"],
    "table_pick": ["--lookat", "0.5,-0.1,0.4", "--distance", "1.6", "--azimuth", "150",
                   "--elevation", "-30"],
    "two_tables": ["--lookat", "0.9,1.1,0.2", "--distance", "5", "--azimuth", "225",
                   "--elevation", "-45"],
}


def snapshots(figures):
    shots = []
    for scene_file in sorted((REPO / "mjcf" / "scenes").glob("*.xml")):
        scene = scene_file.stem
        out = figures / f"scene_{scene}.png"
        run([BIN / "porthos-snapshot", "--scene", scene, "--camera", "overview", "--width", "800",
             "--height", "600", *VIEWS.get(scene, []), "--out", str(out)], timeout=120)
        shots.append({"scene": scene, "file": out.name, "view": " ".join(VIEWS.get(scene, []))})
    return shots
