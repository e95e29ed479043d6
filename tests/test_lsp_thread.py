"""The language server analyses off its event loop (gearlang.lsp.server): while an analysis
runs, the loop answers other requests, and an answer made stale by an edit is dropped.

The analysis is replaced by one that blocks until the test releases it, so what is checked
is the order of events, never how long anything took.
"""

from __future__ import annotations

import asyncio
import threading

import pytest

from gearlang.lsp import server as lsp_server

HANG_GUARD = 6000   # polls of 10 ms before a wait gives up: a guard, not a deadline


class Blocked:
    """An analysis that starts, then waits for `release`."""

    def __init__(self, answer: object) -> None:
        self.started = threading.Event()
        self.release = threading.Event()
        self.threads: list[str] = []
        self.answer = answer

    def __call__(self, path: str) -> object:
        self.threads.append(threading.current_thread().name)
        self.started.set()
        self.release.wait(60)
        return self.answer


async def _until(flag: threading.Event) -> None:
    for _ in range(HANG_GUARD):
        if flag.is_set():
            return
        await asyncio.sleep(0.01)
    raise AssertionError("the analysis never started")


class _Result:
    diagnostics = ["from the analysis"]


def _server(monkeypatch: pytest.MonkeyPatch, blocked: Blocked, versions: list[int]):
    server = lsp_server.GearlangServer()
    monkeypatch.setattr(server.session, "analyze", blocked)
    monkeypatch.setattr(server, "text", lambda uri: ("/x.gear", "", versions[-1]))
    published: list[object] = []
    monkeypatch.setattr(server, "publish", lambda uri, diagnostics: published.append(diagnostics))
    monkeypatch.setattr(lsp_server, "ANALYSIS_DELAY", 0)
    return server, published


def test_the_event_loop_runs_while_an_analysis_does(monkeypatch: pytest.MonkeyPatch) -> None:
    blocked = Blocked("the analysis")
    server, _ = _server(monkeypatch, blocked, [1])

    async def scenario() -> None:
        asked = asyncio.ensure_future(server.analysed("/x.gear"))
        await _until(blocked.started)
        others = await asyncio.gather(asyncio.sleep(0, "hover"), asyncio.sleep(0, "completion"))
        assert others == ["hover", "completion"] and not asked.done()
        blocked.release.set()
        assert await asked == "the analysis"

    asyncio.run(scenario())
    assert blocked.threads and all(name.startswith("gearlang-analysis") for name in blocked.threads)


def test_an_analysis_made_stale_by_an_edit_is_not_published(monkeypatch: pytest.MonkeyPatch) -> None:
    blocked = Blocked(_Result())
    versions = [1]
    server, published = _server(monkeypatch, blocked, versions)

    async def scenario(edit: bool) -> None:
        blocked.started.clear()
        blocked.release.clear()
        waiting = asyncio.ensure_future(server.analyse_later("file:///x.gear", versions[-1]))
        await _until(blocked.started)
        if edit:
            versions.append(versions[-1] + 1)   # the user typed while it ran
        blocked.release.set()
        await waiting

    asyncio.run(scenario(edit=True))
    assert published == []
    asyncio.run(scenario(edit=False))
    assert published == [["from the analysis"]]
