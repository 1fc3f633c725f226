"""Contains shared errors types that can be raised from API functions"""

from typing import Any

import httpx


class UnexpectedStatus(Exception):
    """Raised by api functions when the response status an undocumented status and Client.raise_on_unexpected_status is True"""

    def __init__(self, status_code: int, content: bytes):
        self.status_code = status_code
        self.content = content

        super().__init__(
            f"Unexpected status code: {status_code}\n\nResponse content:\n{content.decode(errors='ignore')}"
        )


class ProblemError(Exception):
    """Raised by every api function when the server answers with an RFC 9457 problem (a 4xx or 5xx
    with `application/problem+json`): the request was refused or could not be served. Carries
    the problem's fields (`status`, `type`, `title`, `detail`, `field` — the request field at
    fault, e.g. `params.w` —, `code`) and the whole `problem` as sent, and the `response`."""

    def __init__(self, response: "httpx.Response"):
        problem: dict[str, Any] = {}
        try:
            body = response.json()
            if isinstance(body, dict):
                problem = body
        except ValueError:
            pass
        self.response = response
        self.problem = problem
        self.status: int = int(problem.get("status", response.status_code))
        self.type: str = str(problem.get("type", "about:blank"))
        self.title: str = str(problem.get("title", response.reason_phrase))
        self.detail: str | None = problem.get("detail")
        self.field: str | None = problem.get("field")
        self.code: str | None = problem.get("code")
        where = f" ({self.field})" if self.field else ""
        super().__init__(
            f"{self.status} {self.title}{where}: {self.detail or ''}".rstrip(": ")
        )


def is_problem(response: "httpx.Response") -> bool:
    """Whether a response is an RFC 9457 problem."""
    return response.status_code >= 400 and response.headers.get(
        "content-type", ""
    ).startswith("application/problem+json")


__all__ = ["ProblemError", "UnexpectedStatus", "is_problem"]
