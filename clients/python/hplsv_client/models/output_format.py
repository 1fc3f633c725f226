from enum import StrEnum


class OutputFormat(StrEnum):
    NAV_MSGS = "nav_msgs"
    POSES = "poses"

    def __str__(self) -> str:
        return str(self.value)
