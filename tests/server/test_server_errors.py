"""Every bad request of every endpoint is a 4xx JSON error that names the field; never a 500."""

import json

import httpx
import pytest
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

TILE = [
    ("lod=99", "query.lod"), ("lod=-1", "query.lod"), ("lod=6", "query.lod"), ("t=nan", "query.t"),
    ("t=inf", "query.t"), ("t=soon", "query.t"), ("format=gif", "query.format"), ("dtype=f64", "query.dtype"),
    ("x=32", "query.x"), ("y=-1", "query.y"), ("w=0", "query.w"), ("h=33", "query.h"), ("cascade=2", "query.cascade"),
    ("cascade=9", "query.cascade"), ("w=6&lod=2", "query.w"), ("colour=red", "query.colour"),
    ("config=0123456789abcdef", "query.config"), ("t=1e308", "query.t"), ("t=4e16", "query.t"),
    ("t=-1.0000001e9", "query.t"),
]
QUERY = [
    (b"not json", "body"), (b"{}", "body.points"), (b'{"points": []}', "body.points"),
    (b'{"points": [[1]]}', "body.points.0"), (b'{"points": [[1, "a"]]}', "body.points.0.1"),
    (b'{"points": [[1, 2]], "t": "later"}', "body.t"), (b'{"points": [[1, 2]], "t": NaN}', "body.t"),
    (b'{"points": [[1, 2]], "radius": 3}', "body.radius"), (b'{"points": [[1, 2e9]]}', "body.points.0.1"),
    (json.dumps({"points": [[0.0, 0.0]] * 10_001}).encode(), "body.points"),
    (b'{"points": [[true, "3"]]}', "body.points.0.0"), (b'{"points": [[1, 2]], "t": "5"}', "body.t"),
    (b'{"points": [[1, 2]], "t": 1e19}', "body.t"),
]
SEA = [({"spectrum": "jonswap", "wind_speed": -3, "fetch": 1e4}, "body.wind_speed"),
       ({"spectrum": "waves"}, "body.spectrum"),
       ({"spectrum": "jonswap", "hs": 2, "tp": 8, "colour": 1}, "body.colour"),
       ([1, 2], "body")]
CLOCK = [({"rate": -1}, "body.rate"), ({"rate": 1e9}, "body.rate"), ({"t": "x"}, "body.t"),
         ({"paused": "maybe"}, "body.paused"), ({"speed": 2}, "body.speed"), ({"rate": False}, "body.rate"),
         ({"rate": "2"}, "body.rate"), ({"t": "5"}, "body.t"), ({"paused": 1}, "body.paused"),
         ({"t": 1e308}, "body.t"), ({"t": -4e16}, "body.t")]


def assert_names(response: httpx.Response, field: str, status: range = range(400, 500)) -> None:
    assert response.status_code in status, (response.status_code, response.text)
    body = response.json()
    assert body["status"] == response.status_code and "Traceback" not in response.text
    assert body["field"] is not None and body["field"].startswith(field), (field, body)
    assert body["error"].startswith(body["field"]) or body["field"] in ("path", "method"), body


def test_bad_tile_requests(shared_service):
    with shared_service.client() as client:
        for query, field in TILE:
            assert_names(client.http.get(f"/v1/tiles/height?{query}"), field)
        assert_names(client.http.get("/v1/tiles/salinity"), "path.channel")
        foam_elsewhere = client.http.get("/v1/tiles/foam?cascade=1")  # the whole surface's, cascade 0's alone
        assert_names(foam_elsewhere, "query.cascade", range(422, 423))
        assert "cascade=0" in foam_elsewhere.json()["error"]
        assert client.http.get("/v1/tiles/foam?cascade=0").status_code == 200
        assert client.http.get("/v1/tiles/height?config=0123456789abcdef").status_code == 409
        big = client.http.get("/v1/tiles/height", params={"w": 32, "h": 32})
        assert big.status_code == 200


def test_bad_queries_sea_and_clock_bodies(shared_service):
    with shared_service.client() as client:
        for body, field in QUERY:
            assert_names(client.http.post("/v1/query", content=body, headers={"content-type": "application/json"}),
                         field)
        for body, field in SEA:
            assert_names(client.http.put("/v1/sea", json=body), field)
        for body, field in CLOCK:
            assert_names(client.http.put("/v1/clock", json=body), field)
        assert client.clock()["rate"] == 1.0  # nothing above changed the service


def test_unknown_paths_methods_and_oversized_bodies(shared_service):
    with shared_service.client() as client:
        assert_names(client.http.get("/v1/weather"), "path")
        assert_names(client.http.delete("/v1/sea"), "method")
        huge = b'{"points": [' + b"[1.0, 2.0]," * 500_000 + b"[1.0, 2.0]]}"
        assert_names(client.http.post("/v1/query", content=huge, headers={"content-type": "application/json"}),
                     "header.content-length")


def test_the_service_log_shows_no_traceback(shared_service):
    test_bad_tile_requests(shared_service)
    assert "Traceback" not in shared_service.log_text()


def test_mutations_need_the_token_and_cors_is_what_was_allowed(start_service, device):
    viewer = "http://viewer.example:8080"
    service = start_service(device, "--size", "16", "--token", "s3cret", "--cors-origin", viewer)
    with service.client() as anonymous, service.client(token="guess") as wrong, service.client("s3cret") as owner:
        for client in (anonymous, wrong):
            assert_names(client.http.put("/v1/clock", json={"paused": True}), "header.authorization", range(401, 402))
            assert_names(client.http.put("/v1/sea", json={"spectrum": "jonswap", "hs": 2.0, "tp": 8.0}),
                         "header.authorization", range(401, 402))
        assert anonymous.clock()["paused"] is False and anonymous.info()["auth"] is True
        assert owner.set_clock(paused=True)["paused"] is True
        asking = {"Origin": viewer, "Access-Control-Request-Method": "PUT",
                  "Access-Control-Request-Headers": "authorization"}
        preflight = anonymous.http.options("/v1/clock", headers=asking)
        assert preflight.status_code == 200 and preflight.headers["access-control-allow-origin"] == viewer
        tile = anonymous.http.get("/v1/tiles/height?t=1", headers={"Origin": viewer})
        assert "x-whitecap-shape" in tile.headers["access-control-expose-headers"].lower()
        other = anonymous.http.get("/v1/health", headers={"Origin": "http://elsewhere.example"})
        assert "access-control-allow-origin" not in other.headers


def _rejected(url: str, message: str | bytes) -> tuple[int, dict]:
    with connect(url, open_timeout=30) as ws:
        assert json.loads(ws.recv(30))["type"] == "hello"
        ws.send(message)
        error = json.loads(ws.recv(30))
        with pytest.raises(ConnectionClosed) as closed:
            ws.recv(30)
    return closed.value.rcvd.code, error


@pytest.mark.parametrize("message,code,field", [
    ('{"type": "subscribe", "channels": ["salinity"]}', 4422, "message.channels"),
    ('{"type": "subscribe", "channels": []}', 4422, "message.channels"),
    ('{"type": "subscribe", "channels": ["height"], "rate": 1000}', 4422, "message.rate"),
    ('{"type": "subscribe", "channels": ["height"], "rate": 1e-300}', 4422, "message.rate"),
    ('{"type": "subscribe", "channels": ["height"], "rate": false}', 4422, "message.rate"),
    ('{"type": "subscribe", "channels": ["height"], "rate": "30"}', 4422, "message.rate"),
    ('{"type": "subscribe", "channels": ["height"], "lod": true}', 4422, "message.lod"),
    ('{"type": "subscribe", "channels": ["height"], "cascades": [5]}', 4422, "message.cascades"),
    ('{"type": "subscribe", "channels": ["foam"], "cascades": [1]}', 4422, "message.cascades"),
    ('{"type": "subscribe", "channels": ["height"], "lod": 9}', 4422, "message.lod"),
    ('{"type": "subscribe", "channels": ["height"], "volume": 3}', 4422, "message.volume"),
    ('{"type": "hello"}', 4422, "message.type"),
    ("[1, 2", 4422, "message"),
    (b"\x00\x01", 4400, "message"),
])
def test_bad_stream_messages_get_an_error_and_a_4xxx_close(shared_service, message, code, field):
    closed, error = _rejected(shared_service.ws_url, message)
    assert error["type"] == "error" and error["field"].startswith(field), error
    assert closed == code == 4000 + error["status"]


def test_subscribers_beyond_the_limit_are_refused(start_service, device):
    service = start_service(device, "--size", "16", "--max-subscribers", "1")
    subscribe = '{"type": "subscribe", "channels": ["height"], "rate": 5}'
    with connect(service.ws_url, open_timeout=30) as first:
        first.recv(30)
        first.send(subscribe)
        assert json.loads(first.recv(30))["type"] == "subscribed"
        closed, error = _rejected(service.ws_url, subscribe)
        assert closed == 4429 and error["status"] == 429
