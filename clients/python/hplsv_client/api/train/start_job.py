from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.job_status import JobStatus
from ...models.train_request import TrainRequest
from ...types import Response


def _get_kwargs(
    *,
    body: TrainRequest,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/train",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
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
    *,
    client: AuthenticatedClient,
    body: TrainRequest,
) -> Response[JobStatus]:
    """Start a training job.

     Answers 202 at once with the job and a `Location` to follow it; the model shows up in
    `/v1/models` when the job succeeds.

    Args:
        body (TrainRequest): A training request. Example: {'config': {'steps': 20000}, 'scenario':
            'queue', 'seed': 3}.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobStatus]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    body: TrainRequest,
) -> JobStatus:
    """Start a training job.

     Answers 202 at once with the job and a `Location` to follow it; the model shows up in
    `/v1/models` when the job succeeds.

    Args:
        body (TrainRequest): A training request. Example: {'config': {'steps': 20000}, 'scenario':
            'queue', 'seed': 3}.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobStatus
    """

    response = sync_detailed(
        client=client,
        body=body,
    )
    # what sync returns is always a success's body: anything else was raised
    if response.parsed is None:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    return response.parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: TrainRequest,
) -> Response[JobStatus]:
    """Start a training job.

     Answers 202 at once with the job and a `Location` to follow it; the model shows up in
    `/v1/models` when the job succeeds.

    Args:
        body (TrainRequest): A training request. Example: {'config': {'steps': 20000}, 'scenario':
            'queue', 'seed': 3}.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobStatus]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: TrainRequest,
) -> JobStatus:
    """Start a training job.

     Answers 202 at once with the job and a `Location` to follow it; the model shows up in
    `/v1/models` when the job succeeds.

    Args:
        body (TrainRequest): A training request. Example: {'config': {'steps': 20000}, 'scenario':
            'queue', 'seed': 3}.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobStatus
    """

    response = await asyncio_detailed(
        client=client,
        body=body,
    )
    if response.parsed is None:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    return response.parsed
