"""/viewer: the web renderer's files from clients/web/ when that folder exists, else a placeholder."""

from pathlib import Path

from fastapi import FastAPI
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles

REPO_WEB = Path(__file__).resolve().parents[3] / "clients" / "web"
PLACEHOLDER = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>whitecap viewer</title></head>
<body><h1>whitecap</h1>
<p>The WebGL viewer is not installed here (no <code>clients/web/</code>). The service is running:
see <a href="/docs">/docs</a>, <a href="/v1/info">/v1/info</a> and
<a href="/v1/tiles/height?format=png">a height preview</a>.</p></body></html>
"""


def mount_viewer(app: FastAPI, folder: Path | None) -> None:
    folder = REPO_WEB if folder is None else folder
    if folder.is_dir():
        app.mount("/viewer", StaticFiles(directory=folder, html=True), name="viewer")
        return

    @app.get("/viewer", response_class=HTMLResponse, include_in_schema=False)
    async def placeholder() -> str:
        return PLACEHOLDER
