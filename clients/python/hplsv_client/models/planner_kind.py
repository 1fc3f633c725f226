from enum import StrEnum


class PlannerKind(StrEnum):
    ASTAR = "astar"
    HPLSV = "hplsv"
    ORACLE = "oracle"
    PROXEMIC = "proxemic"

    def __str__(self) -> str:
        return str(self.value)
