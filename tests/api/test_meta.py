"""Meta endpoints: health, robot description, the served spec, routing errors."""

from porthos_testing import SPEC_PATH


def test_health(client):
    response = client.get("/v1/health")
    assert response.status == 200
    body = response.json()
    assert body["status"] == "ok"
    assert body["scene"] == "empty"


def test_openapi_is_served_verbatim(client):
    response = client.get("/openapi.yaml")
    assert response.status == 200
    assert response.content_type.startswith("application/yaml")
    assert response.body == SPEC_PATH.read_bytes()


def test_robot_lists_joints_with_limits_links_and_cameras(client):
    robot = client.get("/v1/robot").json()
    names = [j["name"] for j in robot["joints"]]
    assert names == ["shoulder_base", "shoulder_pitch", "shoulder_yaw", "elbow_pitch",
                     "wrist_roll", "wrist_yaw", "wrist_pitch", "claw_right", "claw_left"]
    pitch = robot["joints"][1]
    assert (pitch["lower"], pitch["upper"], pitch["effort"]) == (-1.4835, 1.4835, 5.88)
    links = {link["name"]: link["parent"] for link in robot["links"]}
    assert links["base_link"] == "world"
    assert links["link1"] == "link0" and links["claw2"] == "link7"
    kinect = next(c for c in robot["cameras"] if c["name"] == "kinect")
    assert (kinect["width"], kinect["height"]) == (640, 480)
    assert robot["base"]["wheel_radius"] == 0.111
    assert robot["base"]["wheel_separation"] == 0.40
    assert "home" in robot["keyframes"]


def test_unknown_route_is_404(client):
    response = client.get("/v1/nowhere")
    assert response.status == 404
    assert response.json()["error"]["code"] == "unknown_route"


def test_wrong_method_is_405_with_allow(client):
    response = client.post("/v1/state", {})
    assert response.status == 405
    assert response.headers["allow"] == "GET, OPTIONS"
    response = client.delete("/v1/base/velocity")
    assert response.status == 405
    assert response.headers["allow"] == "POST, OPTIONS"


def test_keep_alive_serves_many_requests_on_one_connection(client):
    for _ in range(50):
        assert client.get("/v1/health").status == 200
    assert client.connection.sock is not None
