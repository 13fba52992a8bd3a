"""Latencies of the several-displays bench (whitecap.bench.displays): a sea or clock change until every
follower serves it, a point query's round trip; a row per kind, its p50 and p99."""

from dataclasses import dataclass

import numpy as np

from whitecap.bench.table import Table, ms


@dataclass(frozen=True)
class Latency:
    what: str
    device: str
    seconds: tuple[float, ...]  # empty: not measured, the detail says why
    detail: str = ""
    agrees: bool | None = None  # a follower's point query: the leader's answer, byte for byte

    @property
    def p50_ms(self) -> float | None:
        return 1e3 * float(np.percentile(self.seconds, 50)) if self.seconds else None

    @property
    def p99_ms(self) -> float | None:
        return 1e3 * float(np.percentile(self.seconds, 99)) if self.seconds else None

    def as_dict(self) -> dict:
        return {"what": self.what, "device": self.device, "p50_ms": self.p50_ms, "p99_ms": self.p99_ms,
                "seconds": list(self.seconds), "detail": self.detail, "agrees": self.agrees}


def latency_table(rows: list[Latency]) -> Table:
    body = tuple((r.what, r.device, ms(r.p50_ms), ms(r.p99_ms), str(len(r.seconds)), r.detail) for r in rows)
    return Table("Several displays: latency (ms)", ("what", "device", "p50", "p99", "n", "detail"), body,
                 ("sea change: from the PUT to the leader until every follower serves the new sea version. "
                  "point query: one POST of 1 000 points, encoded per request, to its answer, over one kept-alive "
                  "http.client connection.",))
