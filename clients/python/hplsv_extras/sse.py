"""Following a training job's Server-Sent Events (`GET /v1/train/{job}/events`) as they come:
the generated client reads that route as one text body, which only ends with the job."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import httpx


def follow_training(base_url: str, job_id: str, timeout: float = 3600.0) -> Iterator[dict[str, Any]]:
    """Yields the job (a JobStatus dict) on every `progress` event until its final state."""
    with httpx.stream(
        "GET",
        f"{base_url}/v1/train/{job_id}/events",
        headers={"Accept": "text/event-stream"},
        timeout=httpx.Timeout(timeout, connect=10.0),
    ) as r:
        if r.status_code != 200:
            r.read()
            raise RuntimeError(f"GET /v1/train/{job_id}/events: {r.status_code} {r.text}")
        event, data = None, []
        for line in r.iter_lines():
            if line == "":
                if event == "progress" and data:
                    job = json.loads("\n".join(data))
                    yield job
                    if job.get("state") != "running":
                        return
                event, data = None, []
            elif line.startswith(":"):
                continue  # keep-alive comment
            elif line.startswith("event:"):
                event = line[len("event:") :].strip()
            elif line.startswith("data:"):
                data.append(line[len("data:") :].lstrip())
