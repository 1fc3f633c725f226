from enum import StrEnum


class PlanParamsLayersType0Item(StrEnum):
    GROUPS = "groups"
    QUEUE = "queue"
    WALKERS = "walkers"

    def __str__(self) -> str:
        return str(self.value)
