"""clients/python/README.md's examples run as printed against a real service with a ring."""

import re
import uuid
from pathlib import Path

import pytest
from service_process import ServiceProcess

README = Path(__file__).resolve().parents[2] / "clients" / "python" / "README.md"
EXAMPLES = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)
# What each example prints at N = 32: shapes and dtypes, the error's field, the checks that pass.
PRINTED = (
    ("(32, 32) 12.5 ", "(16, 16, 3) float16", "422 path.channel"),
    ("'type': 'hello'", "(32, 32) (32, 32, 3)", "'type': 'subscribed'"),
    ("subscribed\n", "[('height', 0, (32, 32), 'f16'), ('normal', 0, (32, 32, 3), 'f16')]", "float16"),
    ("32 1 (1000.0,)", " True\n", "True "),
)
CLIENTS = ("Client(", ".stream(", "AsyncStream(", "ShmReader(")


@pytest.fixture(scope="module")
def readme_service(tmp_path_factory):
    ring = f"wc-readme-{uuid.uuid4().hex[:8]}"
    service = ServiceProcess.start(tmp_path_factory.mktemp("readme"), "cpu", "--size", "32", "--shm", ring,
                                   "--fps", "20")
    yield service, ring
    service.stop()


def test_the_readme_has_an_example_of_each_client():
    assert len(EXAMPLES) == len(CLIENTS) and all(name in example for name, example in zip(CLIENTS, EXAMPLES))


@pytest.mark.parametrize("example", range(len(CLIENTS)), ids=("client", "stream", "asyncio", "shm"))
def test_example_runs_against_a_live_service(readme_service, example, capsys):
    service, ring = readme_service
    code = (EXAMPLES[example].replace("ws://127.0.0.1:8000/v1/stream", service.ws_url)
            .replace("http://127.0.0.1:8000", service.url).replace('"whitecap"', repr(ring)))
    exec(compile(code, f"{README.name} example {example + 1}", "exec"), {})
    printed = capsys.readouterr().out
    assert all(text in printed for text in PRINTED[example]), printed
