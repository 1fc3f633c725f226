from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.planner_kind import PlannerKind
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.plan_response import PlanResponse
    from ..models.problem import Problem


T = TypeVar("T", bound="StreamedItem")


@_attrs_define
class StreamedItem:
    """One plan of a streamed batch, a line each, in the order the plans finish: `index` is its
    place in `plans`.

        Example:
            {'index': 3, 'plan': None, 'planner': 'hplsv', 'problem': {'code': 'unavailable', 'detail': 'the ONNX Runtime
                library is not loaded', 'status': 503, 'title': 'Service unavailable', 'type': 'urn:hplsv:problem:unavailable'}}

        Attributes:
            index (int): The plan's place in the request's `plans`. Example: 3.
            planner (PlannerKind): Which social cost the planner adds. Example: hplsv.
            plan (None | PlanResponse | Unset):
            problem (None | Problem | Unset):
    """

    index: int
    planner: PlannerKind
    plan: None | PlanResponse | Unset = UNSET
    problem: None | Problem | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.plan_response import PlanResponse  # noqa: PLC0415
        from ..models.problem import Problem  # noqa: PLC0415

        index = self.index

        planner = self.planner.value

        plan: dict[str, Any] | None | Unset
        if isinstance(self.plan, Unset):
            plan = UNSET
        elif isinstance(self.plan, PlanResponse):
            plan = self.plan.to_dict()
        else:
            plan = self.plan

        problem: dict[str, Any] | None | Unset
        if isinstance(self.problem, Unset):
            problem = UNSET
        elif isinstance(self.problem, Problem):
            problem = self.problem.to_dict()
        else:
            problem = self.problem

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "index": index,
                "planner": planner,
            }
        )
        if plan is not UNSET:
            field_dict["plan"] = plan
        if problem is not UNSET:
            field_dict["problem"] = problem

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.plan_response import PlanResponse  # noqa: PLC0415
        from ..models.problem import Problem  # noqa: PLC0415

        d = dict(src_dict)
        index = d.pop("index")

        planner = PlannerKind(d.pop("planner"))

        def _parse_plan(data: object) -> None | PlanResponse | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                plan_type_1 = PlanResponse.from_dict(data)

                return plan_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PlanResponse | Unset, data)

        plan = _parse_plan(d.pop("plan", UNSET))

        def _parse_problem(data: object) -> None | Problem | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                problem_type_1 = Problem.from_dict(data)

                return problem_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Problem | Unset, data)

        problem = _parse_problem(d.pop("problem", UNSET))

        streamed_item = cls(
            index=index,
            planner=planner,
            plan=plan,
            problem=problem,
        )

        streamed_item.additional_properties = d
        return streamed_item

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
