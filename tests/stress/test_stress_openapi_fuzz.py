"""schemathesis against the real service's OpenAPI (a `whitecap serve` on 127.0.0.1): every operation,
valid and invalid inputs, with the token, and not one response >= 500."""

from collections import Counter

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis.errors import Unsatisfiable

from whitecap.bench.references import settings_at
from whitecap.bench.service import running_service
from whitecap.config import OceanConfig, load_config

from stress_scale import scaled

schemathesis = pytest.importorskip("schemathesis")
from schemathesis.generation import GenerationMode  # noqa: E402

pytestmark = pytest.mark.stress

TOKEN = "fuzz-token"
EXAMPLES = scaled(25)  # per operation and mode


@pytest.fixture(scope="module")
def service(tmp_path_factory):
    base = load_config(None)
    config = OceanConfig(base.sea, settings_at(base, 32, 2, "spectral"))
    with running_service(config, tmp_path_factory.mktemp("fuzz"), None, "--token", TOKEN) as running:
        yield running


def test_no_response_is_a_server_error(service):
    schema = schemathesis.openapi.from_url(service.url + "/openapi.json")
    statuses: Counter = Counter()
    for result in schema.get_all_operations():
        operation = result.ok()
        for mode in (GenerationMode.POSITIVE, GenerationMode.NEGATIVE):
            @settings(max_examples=EXAMPLES, deadline=None, database=None, suppress_health_check=list(HealthCheck))
            @given(case=operation.as_strategy(generation_mode=mode))
            def call(case) -> None:
                response = case.call(base_url=service.url, headers={"Authorization": f"Bearer {TOKEN}"}, timeout=60)
                statuses[operation.label, response.status_code] += 1
                assert response.status_code < 500, (case.method, case.path, case.path_parameters, case.query,
                                                    case.body, response.status_code, response.text[:500])

            try:
                call()
            except Unsatisfiable:  # an operation without parameters has no invalid input to make
                assert mode == GenerationMode.NEGATIVE
    labels = {label for label, _ in statuses}
    assert {"GET /v1/health", "PUT /v1/sea", "GET /v1/tiles/{channel}"} <= labels, labels
    assert any(status == 200 for _, status in statuses) and any(400 <= status < 500 for _, status in statuses)
    assert service.process.poll() is None, service.log_text()[-2000:]  # and the service is still up
