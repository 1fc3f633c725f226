from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.batch_response import BatchResponse
from ...models.plan_batch import PlanBatch
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    *,
    body: PlanBatch,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/plan/batch",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> BatchResponse | Problem | None:
    if response.status_code == 200:
        response_200 = BatchResponse.from_dict(response.json())

        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 408:
        response_408 = Problem.from_dict(response.json())

        return response_408

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())

        return response_415

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if response.status_code == 503:
        response_503 = Problem.from_dict(response.json())

        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[BatchResponse | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: PlanBatch,
) -> Response[BatchResponse | Problem]:
    """Plan one scene with several planners.

     The scene is sent, read (and a stored map looked up) once; each of `plans` is then planned
    as `POST /v1/plan` would plan the scene with those options, the plans side by side on the
    planning slots. What is wrong with the request — its body, scene, a plan's params or model
    — is the batch's 4xx, `field` naming the offender (`plans[2].params.w`); a plan the server
    cannot make although the request is valid (hplsv without ONNX Runtime, say) is a `problem`
    in its item while the others are planned. The request time limit covers the whole batch.

    Args:
        body (PlanBatch): A batch of plans on one scene: the scene's fields, as in a plan request,
            and `plans`,
            the options of each plan. The scene (and its map) is sent and read once for all of them.
            Unknown fields are a 422.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[BatchResponse | Problem]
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
    body: PlanBatch,
) -> BatchResponse | Problem | None:
    """Plan one scene with several planners.

     The scene is sent, read (and a stored map looked up) once; each of `plans` is then planned
    as `POST /v1/plan` would plan the scene with those options, the plans side by side on the
    planning slots. What is wrong with the request — its body, scene, a plan's params or model
    — is the batch's 4xx, `field` naming the offender (`plans[2].params.w`); a plan the server
    cannot make although the request is valid (hplsv without ONNX Runtime, say) is a `problem`
    in its item while the others are planned. The request time limit covers the whole batch.

    Args:
        body (PlanBatch): A batch of plans on one scene: the scene's fields, as in a plan request,
            and `plans`,
            the options of each plan. The scene (and its map) is sent and read once for all of them.
            Unknown fields are a 422.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        BatchResponse | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: PlanBatch,
) -> Response[BatchResponse | Problem]:
    """Plan one scene with several planners.

     The scene is sent, read (and a stored map looked up) once; each of `plans` is then planned
    as `POST /v1/plan` would plan the scene with those options, the plans side by side on the
    planning slots. What is wrong with the request — its body, scene, a plan's params or model
    — is the batch's 4xx, `field` naming the offender (`plans[2].params.w`); a plan the server
    cannot make although the request is valid (hplsv without ONNX Runtime, say) is a `problem`
    in its item while the others are planned. The request time limit covers the whole batch.

    Args:
        body (PlanBatch): A batch of plans on one scene: the scene's fields, as in a plan request,
            and `plans`,
            the options of each plan. The scene (and its map) is sent and read once for all of them.
            Unknown fields are a 422.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[BatchResponse | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: PlanBatch,
) -> BatchResponse | Problem | None:
    """Plan one scene with several planners.

     The scene is sent, read (and a stored map looked up) once; each of `plans` is then planned
    as `POST /v1/plan` would plan the scene with those options, the plans side by side on the
    planning slots. What is wrong with the request — its body, scene, a plan's params or model
    — is the batch's 4xx, `field` naming the offender (`plans[2].params.w`); a plan the server
    cannot make although the request is valid (hplsv without ONNX Runtime, say) is a `problem`
    in its item while the others are planned. The request time limit covers the whole batch.

    Args:
        body (PlanBatch): A batch of plans on one scene: the scene's fields, as in a plan request,
            and `plans`,
            the options of each plan. The scene (and its map) is sent and read once for all of them.
            Unknown fields are a 422.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        BatchResponse | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
