from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.plan_request import PlanRequest
from ...models.plan_response import PlanResponse
from ...types import Response


def _get_kwargs(
    *,
    body: PlanRequest,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/plan",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> PlanResponse | None:
    if errors.is_problem(response):
        raise errors.ProblemError(response)
    if response.status_code == 200:
        response_200 = PlanResponse.from_dict(response.json())

        return response_200

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[PlanResponse]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: PlanRequest,
) -> Response[PlanResponse]:
    """Plan a path.

     Plans from `start` to `goal` on the heading lattice, minimising
    f = g_n + h_n + w·(g_s + h_s) with the chosen planner's social cost. A learned cost is
    evaluated where the search reads it, a tile of cells at a time (`rows_evaluated` says how
    much), and the tiles are cached per scene, so replanning from a new start costs the search
    and whatever new ground it covers.

    Args:
        body (PlanRequest): A plan request: a scene (map, start, goal, people, allow_unknown) plus
            the options of one
            plan, side by side in one object. Unknown fields are a 422.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[PlanResponse]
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
    client: AuthenticatedClient | Client,
    body: PlanRequest,
) -> PlanResponse:
    """Plan a path.

     Plans from `start` to `goal` on the heading lattice, minimising
    f = g_n + h_n + w·(g_s + h_s) with the chosen planner's social cost. A learned cost is
    evaluated where the search reads it, a tile of cells at a time (`rows_evaluated` says how
    much), and the tiles are cached per scene, so replanning from a new start costs the search
    and whatever new ground it covers.

    Args:
        body (PlanRequest): A plan request: a scene (map, start, goal, people, allow_unknown) plus
            the options of one
            plan, side by side in one object. Unknown fields are a 422.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        PlanResponse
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
    client: AuthenticatedClient | Client,
    body: PlanRequest,
) -> Response[PlanResponse]:
    """Plan a path.

     Plans from `start` to `goal` on the heading lattice, minimising
    f = g_n + h_n + w·(g_s + h_s) with the chosen planner's social cost. A learned cost is
    evaluated where the search reads it, a tile of cells at a time (`rows_evaluated` says how
    much), and the tiles are cached per scene, so replanning from a new start costs the search
    and whatever new ground it covers.

    Args:
        body (PlanRequest): A plan request: a scene (map, start, goal, people, allow_unknown) plus
            the options of one
            plan, side by side in one object. Unknown fields are a 422.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[PlanResponse]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: PlanRequest,
) -> PlanResponse:
    """Plan a path.

     Plans from `start` to `goal` on the heading lattice, minimising
    f = g_n + h_n + w·(g_s + h_s) with the chosen planner's social cost. A learned cost is
    evaluated where the search reads it, a tile of cells at a time (`rows_evaluated` says how
    much), and the tiles are cached per scene, so replanning from a new start costs the search
    and whatever new ground it covers.

    Args:
        body (PlanRequest): A plan request: a scene (map, start, goal, people, allow_unknown) plus
            the options of one
            plan, side by side in one object. Unknown fields are a 422.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        PlanResponse
    """

    response = await asyncio_detailed(
        client=client,
        body=body,
    )
    if response.parsed is None:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    return response.parsed
