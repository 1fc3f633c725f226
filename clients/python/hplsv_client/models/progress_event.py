from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="ProgressEvent")


@_attrs_define
class ProgressEvent:
    """One Server-Sent Event of `GET /v1/train/{job}/events`, as an event-stream parser yields it.

    Example:
        {'data': '{"id":"job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54","state":"running"}', 'event': 'progress'}

    Attributes:
        event (str): The event type: always `progress`. Example: progress.
        data (str): The job as JSON: a `JobStatus` whose `curve` holds only the newest point. Example:
            {"id":"job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54","state":"running"}.
    """

    event: str
    data: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        event = self.event

        data = self.data

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "event": event,
                "data": data,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        event = d.pop("event")

        data = d.pop("data")

        progress_event = cls(
            event=event,
            data=data,
        )

        progress_event.additional_properties = d
        return progress_event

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
