from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.progress_event import ProgressEvent
from ...types import Response


def _get_kwargs(
    job: str,
) -> dict[str, Any]:
    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/train/{job}/events".format(
            job=quote(str(job), safe=""),
        ),
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ProgressEvent | str | None:
    if errors.is_problem(response):
        raise errors.ProblemError(response)
    if response.status_code == 200:

        def _parse_response_200(data: object) -> ProgressEvent | str:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_progress_stream_type_0 = ProgressEvent.from_dict(data)

                return componentsschemas_progress_stream_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(ProgressEvent | str, data)

        response_200 = _parse_response_200(response.text)

        return response_200

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[ProgressEvent | str]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    job: str,
    *,
    client: AuthenticatedClient | Client,
) -> Response[ProgressEvent | str]:
    """Follow a job as Server-Sent Events.

     One `progress` event (data: the job, with only the newest curve point) now and on every
    change; the stream ends after the job's final state.

    Args:
        job (str):

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProgressEvent | str]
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
    client: AuthenticatedClient | Client,
) -> ProgressEvent | str:
    """Follow a job as Server-Sent Events.

     One `progress` event (data: the job, with only the newest curve point) now and on every
    change; the stream ends after the job's final state.

    Args:
        job (str):

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProgressEvent | str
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
    client: AuthenticatedClient | Client,
) -> Response[ProgressEvent | str]:
    """Follow a job as Server-Sent Events.

     One `progress` event (data: the job, with only the newest curve point) now and on every
    change; the stream ends after the job's final state.

    Args:
        job (str):

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProgressEvent | str]
    """

    kwargs = _get_kwargs(
        job=job,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    job: str,
    *,
    client: AuthenticatedClient | Client,
) -> ProgressEvent | str:
    """Follow a job as Server-Sent Events.

     One `progress` event (data: the job, with only the newest curve point) now and on every
    change; the stream ends after the job's final state.

    Args:
        job (str):

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProgressEvent | str
    """

    response = await asyncio_detailed(
        job=job,
        client=client,
    )
    if response.parsed is None:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    return response.parsed
