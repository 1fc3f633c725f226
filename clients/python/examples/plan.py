"""The README's example, as a user writes it: plan on a map_server map, print the path's length;
a request the server refuses raises `ProblemError` naming the field. Checked by
`mypy --strict` in scripts/clients.sh; run it against a server:

    python plan.py http://localhost:8080
"""

import sys
from pathlib import Path

from hplsv_client import Client, ProblemError
from hplsv_client.api.plan import plan
from hplsv_client.models import PlanRequest, PlanResponse
from hplsv_extras import load_map

ROOM = Path(__file__).resolve().parents[3] / "examples" / "maps" / "room.yaml"


def length_of(client: Client, w: float) -> float:
    """The oracle's path length across the room, metres, at social weight `w`."""
    req = PlanRequest.from_dict(
        {
            "map": load_map(str(ROOM)),
            "start": {"x": 0, "y": 0, "yaw": 0},
            "goal": {"x": 3.2, "y": -1.0},
            "planner": "oracle",
            "params": {"w": w},
        }
    )
    res: PlanResponse = plan.sync(client=client, body=req)
    return res.length_m


def main(base_url: str) -> int:
    client = Client(base_url=base_url)
    print(f"{length_of(client, 10.0):.2f} m")
    try:
        length_of(client, -1.0)
    except ProblemError as e:
        # 422 params.w: below its range
        print(f"{e.status} {e.field}: {e.detail}")
        return 0
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "http://localhost:8080"))
