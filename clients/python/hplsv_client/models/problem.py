from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="Problem")


@_attrs_define
class Problem:
    """An RFC 9457 problem detail.

    Example:
        {'code': 'start_off_map', 'detail': 'start: is off the map', 'field': 'start', 'status': 422, 'title': 'Invalid
            request', 'type': 'urn:hplsv:problem:invalid-scene'}

    Attributes:
        type_ (str): A URI naming the kind of problem. Example: urn:hplsv:problem:invalid-scene.
        title (str): A short summary of the kind of problem. Example: Invalid scene.
        status (int): The HTTP status code. Example: 422.
        detail (str): What went wrong with this request, in words. Example: start: is off the map.
        code (str): What went wrong, for a program to act on: for a plan that cannot be made one of
            `start_off_map`, `goal_off_map`, `start_occupied`, `goal_occupied`, `timeout`,
            `no_path`, `invalid_planner`, `invalid_request`, `internal` (the table that maps them to
            Nav2's ComputePathToPose error codes is `planner/codes.rs`, docs/ros.md); otherwise the
            problem type's name in snake case (`malformed_json`, `not_found`, `too_large`,
            `unauthorized`, `unavailable`, `body_timeout`, …). Example: start_off_map.
        field (None | str | Unset): The offending request field as a dotted path (`start.x`, `people[2].yaw`,
            `map.data`), when one is to blame. Example: start.
    """

    type_: str
    title: str
    status: int
    detail: str
    code: str
    field: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        type_ = self.type_

        title = self.title

        status = self.status

        detail = self.detail

        code = self.code

        field: None | str | Unset
        if isinstance(self.field, Unset):
            field = UNSET
        else:
            field = self.field

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "type": type_,
                "title": title,
                "status": status,
                "detail": detail,
                "code": code,
            }
        )
        if field is not UNSET:
            field_dict["field"] = field

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        type_ = d.pop("type")

        title = d.pop("title")

        status = d.pop("status")

        detail = d.pop("detail")

        code = d.pop("code")

        def _parse_field(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        field = _parse_field(d.pop("field", UNSET))

        problem = cls(
            type_=type_,
            title=title,
            status=status,
            detail=detail,
            code=code,
            field=field,
        )

        problem.additional_properties = d
        return problem

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
