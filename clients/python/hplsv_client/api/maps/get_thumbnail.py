from http import HTTPStatus
from io import BytesIO
from typing import Any, cast
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...types import UNSET, File, Response, Unset


def _get_kwargs(
    name: str,
    *,
    size: int | Unset = UNSET,
) -> dict[str, Any]:
    params: dict[str, Any] = {}

    params["size"] = size

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/maps/{name}/thumbnail".format(
            name=quote(str(name), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Any | File | None:
    if errors.is_problem(response):
        raise errors.ProblemError(response)
    if response.status_code == 200:
        response_200 = File(payload=BytesIO(response.content))

        return response_200

    if response.status_code == 304:
        response_304 = cast(Any, None)
        return response_304

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Any | File]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    size: int | Unset = UNSET,
) -> Response[Any | File]:
    """Get a map's thumbnail.

     A small greyscale PNG of the map in map_saver's shades (free white, occupied black, unknown
    grey) with its last row at the top, each pixel the most occupied of the cells it covers so
    thin walls stay visible. Its `ETag` changes with the picture; `If-None-Match` with it is a
    304.

    Args:
        name (str):
        size (int | Unset): The picture's longer side, pixels (16 to 256; a smaller map keeps its
            own size). Default 128.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | File]
    """

    kwargs = _get_kwargs(
        name=name,
        size=size,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    size: int | Unset = UNSET,
) -> Any | File:
    """Get a map's thumbnail.

     A small greyscale PNG of the map in map_saver's shades (free white, occupied black, unknown
    grey) with its last row at the top, each pixel the most occupied of the cells it covers so
    thin walls stay visible. Its `ETag` changes with the picture; `If-None-Match` with it is a
    304.

    Args:
        name (str):
        size (int | Unset): The picture's longer side, pixels (16 to 256; a smaller map keeps its
            own size). Default 128.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | File
    """

    response = sync_detailed(
        name=name,
        client=client,
        size=size,
    )
    # what sync returns is always a success's body: anything else was raised
    if response.parsed is None:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    return response.parsed


async def asyncio_detailed(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    size: int | Unset = UNSET,
) -> Response[Any | File]:
    """Get a map's thumbnail.

     A small greyscale PNG of the map in map_saver's shades (free white, occupied black, unknown
    grey) with its last row at the top, each pixel the most occupied of the cells it covers so
    thin walls stay visible. Its `ETag` changes with the picture; `If-None-Match` with it is a
    304.

    Args:
        name (str):
        size (int | Unset): The picture's longer side, pixels (16 to 256; a smaller map keeps its
            own size). Default 128.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | File]
    """

    kwargs = _get_kwargs(
        name=name,
        size=size,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    size: int | Unset = UNSET,
) -> Any | File:
    """Get a map's thumbnail.

     A small greyscale PNG of the map in map_saver's shades (free white, occupied black, unknown
    grey) with its last row at the top, each pixel the most occupied of the cells it covers so
    thin walls stay visible. Its `ETag` changes with the picture; `If-None-Match` with it is a
    304.

    Args:
        name (str):
        size (int | Unset): The picture's longer side, pixels (16 to 256; a smaller map keeps its
            own size). Default 128.

    Raises:
        errors.ProblemError: If the server answers with a problem (a 4xx or 5xx, RFC 9457): its status, type, detail and field.
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | File
    """

    response = await asyncio_detailed(
        name=name,
        client=client,
        size=size,
    )
    if response.parsed is None:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    return response.parsed
