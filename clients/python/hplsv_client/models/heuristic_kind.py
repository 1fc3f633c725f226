from enum import StrEnum


class HeuristicKind(StrEnum):
    EUCLIDEAN = "euclidean"
    OBSTACLE_AWARE = "obstacle_aware"

    def __str__(self) -> str:
        return str(self.value)
