"""docker/: a small runtime image run by a non-root user, its dependency layer cached apart from the
source, and compose and the image agreeing on the command, the viewer and the healthcheck."""

import re
import subprocess
import sys
import tomllib
from pathlib import Path

import yaml

from whitecap.config import load_config

REPO = Path(__file__).resolve().parents[1]
DOCKERFILE = (REPO / "docker" / "Dockerfile").read_text()
COMPOSE = yaml.safe_load((REPO / "docker" / "compose.yaml").read_text())["services"]["whitecap"]
SERVE = ["whitecap", "serve", "--host", "0.0.0.0"]


def instructions(text: str) -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments) with continuation lines joined and comments dropped."""
    joined = re.sub(r"\\\n(?:\s*#.*\n)*", " ", "\n".join(l for l in text.splitlines() if not l.lstrip().startswith("#")))
    return [(line.split(None, 1)[0].upper(), line.split(None, 1)[1]) for line in joined.splitlines() if line.strip()]


def stages() -> list[list[tuple[str, str]]]:
    found: list[list[tuple[str, str]]] = []
    for step in instructions(DOCKERFILE):
        if step[0] == "FROM":
            found.append([])
        if found:
            found[-1].append(step)
    return found


def first(stage: list[tuple[str, str]], keyword: str, containing: str) -> int:
    return next(i for i, (k, args) in enumerate(stage) if k == keyword and containing in args)


def test_runtime_stage_has_no_test_tools_and_no_compiler():
    runtime = " ".join(args for _, args in stages()[-1])
    assert "[dev]" not in DOCKERFILE and "pytest" not in DOCKERFILE
    assert not re.search(r"\b(gcc|g\+\+|build-essential|clang)\b(?!-)", runtime), runtime


def test_runtime_stage_runs_as_a_user_other_than_root():
    runtime = stages()[-1]
    users = [args.split(":")[0].strip() for k, args in runtime if k == "USER"]
    assert users and users[-1] not in ("root", "0")
    assert first(runtime, "USER", "") < first(runtime, "CMD", "")


def test_dependencies_install_before_the_source_is_copied():
    build = stages()[0]
    dependencies = first(build, "RUN", "pip install")
    assert first(build, "COPY", "pyproject.toml") < dependencies < first(build, "COPY", "service")
    assert dependencies < first(build, "COPY", "kernels")
    assert "--no-deps" in build[first(build, "RUN", "pip install --no-deps")][1]


def test_the_dependency_list_is_read_from_pyproject(tmp_path):
    """The image's requirements are pyproject's runtime dependencies, by the Dockerfile's own command."""
    command = re.search(r'python -c "(.*?)"', DOCKERFILE, re.S).group(1)
    (tmp_path / "pyproject.toml").write_bytes((REPO / "pyproject.toml").read_bytes())
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]

    def listed(extras: str) -> list[str]:
        return subprocess.run([sys.executable, "-c", command], cwd=tmp_path, capture_output=True, text=True, check=True,
                              env={"EXTRAS": extras}).stdout.splitlines()

    assert listed("") == project["dependencies"]
    assert listed("intel-cpu") == project["dependencies"] + project["optional-dependencies"]["intel-cpu"]
    assert 'ARG EXTRAS=""' in DOCKERFILE


def test_every_copied_path_exists():
    sources = [args.split()[:-1] for k, args in instructions(DOCKERFILE) if k == "COPY" and "--from" not in args]
    assert sources and all((REPO / s).exists() for group in sources for s in group)


def test_image_and_compose_serve_the_viewer_and_check_health():
    cmd = yaml.safe_load(re.search(r"^CMD (\[.*\])$", DOCKERFILE, re.M).group(1))
    viewer = re.search(r"^COPY clients/web (\S+)$", DOCKERFILE, re.M).group(1)
    for command in (cmd, COMPOSE["command"]):
        assert command[:4] == SERVE and command[command.index("--viewer") + 1] == viewer
    assert COMPOSE["build"] == {"context": "..", "dockerfile": "docker/Dockerfile"}
    assert "/v1/health" in " ".join(COMPOSE["healthcheck"]["test"]) and "/v1/health" in DOCKERFILE
    config = COMPOSE["command"][COMPOSE["command"].index("--config") + 1]
    mount = next(v for v in COMPOSE["volumes"] if v.endswith(":/config:ro"))
    assert load_config(REPO / "docker" / mount.split(":")[0] / Path(config).name).ocean.size >= 16
