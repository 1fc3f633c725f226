from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.default_model import DefaultModel
from ...models.model_info import ModelInfo
from ...types import Response


def _get_kwargs(
    *,
    body: DefaultModel,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "put",
        "url": "/v1/models/default",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ModelInfo | None:
    if errors.is_problem(response):
        raise errors.ProblemError(response)
    if response.status_code == 200:
        response_200 = ModelInfo.from_dict(response.json())

        return response_200

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[ModelInfo]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: DefaultModel,
) -> Response[ModelInfo]:
    """Make a model the default.

     From now on, plans that name no model use it, for every client, and it stays the default
    after a restart (unless the server is started with `--default-model`). Authorised.

    Args:
        body (DefaultModel): Which model to make the default. Example: {'id': 'queue-v8'}.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ModelInfo]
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
    body: DefaultModel,
) -> ModelInfo:
    """Make a model the default.

     From now on, plans that name no model use it, for every client, and it stays the default
    after a restart (unless the server is started with `--default-model`). Authorised.

    Args:
        body (DefaultModel): Which model to make the default. Example: {'id': 'queue-v8'}.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ModelInfo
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
    body: DefaultModel,
) -> Response[ModelInfo]:
    """Make a model the default.

     From now on, plans that name no model use it, for every client, and it stays the default
    after a restart (unless the server is started with `--default-model`). Authorised.

    Args:
        body (DefaultModel): Which model to make the default. Example: {'id': 'queue-v8'}.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ModelInfo]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: DefaultModel,
) -> ModelInfo:
    """Make a model the default.

     From now on, plans that name no model use it, for every client, and it stays the default
    after a restart (unless the server is started with `--default-model`). Authorised.

    Args:
        body (DefaultModel): Which model to make the default. Example: {'id': 'queue-v8'}.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ModelInfo
    """

    response = await asyncio_detailed(
        client=client,
        body=body,
    )
    if response.parsed is None:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    return response.parsed
