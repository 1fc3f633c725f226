from enum import StrEnum


class MapMode(StrEnum):
    RAW = "raw"
    SCALE = "scale"
    TRINARY = "trinary"

    def __str__(self) -> str:
        return str(self.value)
