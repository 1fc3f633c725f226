from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.batch_response import BatchResponse
from ...models.plan_batch import PlanBatch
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
) -> BatchResponse | None:
    if errors.is_problem(response):
        raise errors.ProblemError(response)
    if response.status_code == 200:
        response_200 = BatchResponse.from_dict(response.json())

        return response_200

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[BatchResponse]:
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
) -> Response[BatchResponse]:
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
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[BatchResponse]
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
) -> BatchResponse:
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
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        BatchResponse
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
    body: PlanBatch,
) -> Response[BatchResponse]:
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
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[BatchResponse]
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
) -> BatchResponse:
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
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        BatchResponse
    """

    response = await asyncio_detailed(
        client=client,
        body=body,
    )
    if response.parsed is None:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    return response.parsed
