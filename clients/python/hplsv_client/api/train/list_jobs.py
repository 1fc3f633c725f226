from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.job_list import JobList
from ...models.problem import Problem
from ...types import Response


def _get_kwargs() -> dict[str, Any]:
    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/train",
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> JobList | Problem | None:
    if response.status_code == 200:
        response_200 = JobList.from_dict(response.json())

        return response_200

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())

        return response_403

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[JobList | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
) -> Response[JobList | Problem]:
    """List training jobs.

     This server's jobs, running and finished (the newest `--max-kept-jobs` are kept).
    Authorised as writes are: the list holds every job's id, config and description, and an id
    is what lets a client follow a job, so only those who may start or cancel jobs see all of
    them. A job's own routes stay open to whoever holds its id (the 202's `Location`).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobList | Problem]
    """

    kwargs = _get_kwargs()

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
) -> JobList | Problem | None:
    """List training jobs.

     This server's jobs, running and finished (the newest `--max-kept-jobs` are kept).
    Authorised as writes are: the list holds every job's id, config and description, and an id
    is what lets a client follow a job, so only those who may start or cancel jobs see all of
    them. A job's own routes stay open to whoever holds its id (the 202's `Location`).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobList | Problem
    """

    return sync_detailed(
        client=client,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
) -> Response[JobList | Problem]:
    """List training jobs.

     This server's jobs, running and finished (the newest `--max-kept-jobs` are kept).
    Authorised as writes are: the list holds every job's id, config and description, and an id
    is what lets a client follow a job, so only those who may start or cancel jobs see all of
    them. A job's own routes stay open to whoever holds its id (the 202's `Location`).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobList | Problem]
    """

    kwargs = _get_kwargs()

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
) -> JobList | Problem | None:
    """List training jobs.

     This server's jobs, running and finished (the newest `--max-kept-jobs` are kept).
    Authorised as writes are: the list holds every job's id, config and description, and an id
    is what lets a client follow a job, so only those who may start or cancel jobs see all of
    them. A job's own routes stay open to whoever holds its id (the 202's `Location`).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobList | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
        )
    ).parsed
