from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.map_info import MapInfo
from ...models.map_upload import MapUpload
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    name: str,
    *,
    body: MapUpload,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "put",
        "url": "/v1/maps/{name}".format(
            name=quote(str(name), safe=""),
        ),
    }

    _kwargs["files"] = body.to_multipart()

    headers["Content-Type"] = "multipart/form-data; boundary=+++"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> MapInfo | Problem | None:
    if response.status_code == 200:
        response_200 = MapInfo.from_dict(response.json())

        return response_200

    if response.status_code == 201:
        response_201 = MapInfo.from_dict(response.json())

        return response_201

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())

        return response_403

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

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[MapInfo | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    name: str,
    *,
    client: AuthenticatedClient,
    body: MapUpload,
) -> Response[MapInfo | Problem]:
    """Store a map.

     Creates or replaces the map `name` from a map_server YAML and its PGM or PNG image, read the
    way Nav2's map_server reads them. Both are checked (the image decoded) before anything is
    written, so a bad upload changes nothing. Every server sharing the maps directory plans on
    the new map from its next request. Authorised.

    Args:
        name (str):
        body (MapUpload): A map upload: map_server's two files as multipart/form-data parts.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MapInfo | Problem]
    """

    kwargs = _get_kwargs(
        name=name,
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    name: str,
    *,
    client: AuthenticatedClient,
    body: MapUpload,
) -> MapInfo | Problem | None:
    """Store a map.

     Creates or replaces the map `name` from a map_server YAML and its PGM or PNG image, read the
    way Nav2's map_server reads them. Both are checked (the image decoded) before anything is
    written, so a bad upload changes nothing. Every server sharing the maps directory plans on
    the new map from its next request. Authorised.

    Args:
        name (str):
        body (MapUpload): A map upload: map_server's two files as multipart/form-data parts.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MapInfo | Problem
    """

    return sync_detailed(
        name=name,
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    name: str,
    *,
    client: AuthenticatedClient,
    body: MapUpload,
) -> Response[MapInfo | Problem]:
    """Store a map.

     Creates or replaces the map `name` from a map_server YAML and its PGM or PNG image, read the
    way Nav2's map_server reads them. Both are checked (the image decoded) before anything is
    written, so a bad upload changes nothing. Every server sharing the maps directory plans on
    the new map from its next request. Authorised.

    Args:
        name (str):
        body (MapUpload): A map upload: map_server's two files as multipart/form-data parts.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MapInfo | Problem]
    """

    kwargs = _get_kwargs(
        name=name,
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    name: str,
    *,
    client: AuthenticatedClient,
    body: MapUpload,
) -> MapInfo | Problem | None:
    """Store a map.

     Creates or replaces the map `name` from a map_server YAML and its PGM or PNG image, read the
    way Nav2's map_server reads them. Both are checked (the image decoded) before anything is
    written, so a bad upload changes nothing. Every server sharing the maps directory plans on
    the new map from its next request. Authorised.

    Args:
        name (str):
        body (MapUpload): A map upload: map_server's two files as multipart/form-data parts.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MapInfo | Problem
    """

    return (
        await asyncio_detailed(
            name=name,
            client=client,
            body=body,
        )
    ).parsed
