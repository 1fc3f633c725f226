from enum import StrEnum


class Reason(StrEnum):
    GOAL_OCCUPIED = "goal_occupied"
    LIMIT = "limit"
    REACHED = "reached"
    UNREACHABLE = "unreachable"

    def __str__(self) -> str:
        return str(self.value)
