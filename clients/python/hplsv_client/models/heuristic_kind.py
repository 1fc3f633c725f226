from enum import StrEnum


class HeuristicKind(StrEnum):
    EUCLIDEAN = "euclidean"
    OBSTACLE_AWARE = "obstacle_aware"
    OBSTACLE_AWARE2D = "obstacle_aware2d"

    def __str__(self) -> str:
        return str(self.value)
