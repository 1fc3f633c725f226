from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="EvalRow")


@_attrs_define
class EvalRow:
    """One row of the table: a planner on a set.

    Example:
        {'cases': 40, 'cut_pct': 0.0, 'expanded_vs_oracle': 1.9, 'found_pct': 100.0, 'length_vs_astar': 1.15,
            'length_vs_oracle': 1.01, 'mean_expanded': 220.0, 'mean_ms': 0.4, 'missed_vs_oracle': 0, 'planner': 'hplsv',
            'set': 'demo 30×30'}

    Attributes:
        set_ (str): The evaluation set. Example: demo 30×30.
        planner (str): The planner. Example: hplsv.
        cases (int): Cases in the set. Example: 40.
        found_pct (float): Share of cases with a path, %. Example: 100.0.
        cut_pct (float): Share of found paths that enter the zone of any of the set's layers, %. Example: 0.0.
        length_vs_oracle (float): Mean path length over the oracle's, on cases both found. Example: 1.01.
        missed_vs_oracle (int): Cases where the oracle found a path and this planner did not. Example: 0.
        length_vs_astar (float): Mean path length over plain A*'s, on cases both found. Example: 1.15.
        expanded_vs_oracle (float): Mean expansions over the oracle's, on cases both found: whether the social heuristic
            narrows the search as much as the exact cost does. Example: 1.9.
        mean_expanded (float): Mean states expanded per case. Example: 220.0.
        mean_ms (float): Mean planning time per case, ms. Example: 0.4.
    """

    set_: str
    planner: str
    cases: int
    found_pct: float
    cut_pct: float
    length_vs_oracle: float
    missed_vs_oracle: int
    length_vs_astar: float
    expanded_vs_oracle: float
    mean_expanded: float
    mean_ms: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        set_ = self.set_

        planner = self.planner

        cases = self.cases

        found_pct = self.found_pct

        cut_pct = self.cut_pct

        length_vs_oracle = self.length_vs_oracle

        missed_vs_oracle = self.missed_vs_oracle

        length_vs_astar = self.length_vs_astar

        expanded_vs_oracle = self.expanded_vs_oracle

        mean_expanded = self.mean_expanded

        mean_ms = self.mean_ms

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "set": set_,
                "planner": planner,
                "cases": cases,
                "found_pct": found_pct,
                "cut_pct": cut_pct,
                "length_vs_oracle": length_vs_oracle,
                "missed_vs_oracle": missed_vs_oracle,
                "length_vs_astar": length_vs_astar,
                "expanded_vs_oracle": expanded_vs_oracle,
                "mean_expanded": mean_expanded,
                "mean_ms": mean_ms,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        set_ = d.pop("set")

        planner = d.pop("planner")

        cases = d.pop("cases")

        found_pct = d.pop("found_pct")

        cut_pct = d.pop("cut_pct")

        length_vs_oracle = d.pop("length_vs_oracle")

        missed_vs_oracle = d.pop("missed_vs_oracle")

        length_vs_astar = d.pop("length_vs_astar")

        expanded_vs_oracle = d.pop("expanded_vs_oracle")

        mean_expanded = d.pop("mean_expanded")

        mean_ms = d.pop("mean_ms")

        eval_row = cls(
            set_=set_,
            planner=planner,
            cases=cases,
            found_pct=found_pct,
            cut_pct=cut_pct,
            length_vs_oracle=length_vs_oracle,
            missed_vs_oracle=missed_vs_oracle,
            length_vs_astar=length_vs_astar,
            expanded_vs_oracle=expanded_vs_oracle,
            mean_expanded=mean_expanded,
            mean_ms=mean_ms,
        )

        eval_row.additional_properties = d
        return eval_row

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
