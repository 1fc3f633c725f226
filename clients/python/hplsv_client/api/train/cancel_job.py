from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.job_status import JobStatus
from ...types import Response


def _get_kwargs(
    job: str,
) -> dict[str, Any]:
    _kwargs: dict[str, Any] = {
        "method": "delete",
        "url": "/v1/train/{job}".format(
            job=quote(str(job), safe=""),
        ),
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> JobStatus | None:
    if errors.is_problem(response):
        raise errors.ProblemError(response)
    if response.status_code == 202:
        response_202 = JobStatus.from_dict(response.json())

        return response_202

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[JobStatus]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    job: str,
    *,
    client: AuthenticatedClient,
) -> Response[JobStatus]:
    """Cancel a running job.

     The job stops at its next step and installs nothing. Authorised.

    Args:
        job (str):

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobStatus]
    """

    kwargs = _get_kwargs(
        job=job,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    job: str,
    *,
    client: AuthenticatedClient,
) -> JobStatus:
    """Cancel a running job.

     The job stops at its next step and installs nothing. Authorised.

    Args:
        job (str):

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobStatus
    """

    response = sync_detailed(
        job=job,
        client=client,
    )
    # what sync returns is always a success's body: anything else was raised
    if response.parsed is None:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    return response.parsed


async def asyncio_detailed(
    job: str,
    *,
    client: AuthenticatedClient,
) -> Response[JobStatus]:
    """Cancel a running job.

     The job stops at its next step and installs nothing. Authorised.

    Args:
        job (str):

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobStatus]
    """

    kwargs = _get_kwargs(
        job=job,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    job: str,
    *,
    client: AuthenticatedClient,
) -> JobStatus:
    """Cancel a running job.

     The job stops at its next step and installs nothing. Authorised.

    Args:
        job (str):

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobStatus
    """

    response = await asyncio_detailed(
        job=job,
        client=client,
    )
    if response.parsed is None:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    return response.parsed
