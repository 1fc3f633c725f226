"""A ROS 2 node that plans with hplsv: it keeps the latest /map and /people, and answers
nav_msgs/srv/GetPlan (start, goal → Path, the shape of Nav2's ComputePathToPose) by posting the
scene to hplsv and returning its nav_msgs output.

    pip install ./clients/python            # in the ROS environment
    HPLSV_URL=http://localhost:8080 python3 clients/python/examples/ros_node.py
    ros2 service call /hplsv/plan nav_msgs/srv/GetPlan "{start: ..., goal: ...}"

People come from a geometry_msgs/PoseArray on /people (a tracker's output); swap in your
tracker's message as needed. The conversions are hplsv_extras' and are tested without ROS.
"""

import os

import rclpy
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PoseArray, PoseStamped
from hplsv_client import Client
from hplsv_client.api.plan import plan as plan_api
from hplsv_client.models import PlanRequest
from hplsv_extras import grid_from_occupancy_grid, path_from_response, pose_from_msg
from nav_msgs.msg import OccupancyGrid, Path
from nav_msgs.srv import GetPlan
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from std_msgs.msg import Header


class MsgTypes:
    Path, PoseStamped, Header, Time = Path, PoseStamped, Header, Time


class HplsvPlanner(Node):
    def __init__(self) -> None:
        super().__init__("hplsv_planner")
        self.client = Client(base_url=os.environ.get("HPLSV_URL", "http://localhost:8080"))
        self.grid = None
        self.people = []
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.create_subscription(OccupancyGrid, "map", self.on_map, latched)
        self.create_subscription(PoseArray, "people", self.on_people, 10)
        self.create_service(GetPlan, "hplsv/plan", self.on_plan)

    def on_map(self, msg: OccupancyGrid) -> None:
        self.grid = grid_from_occupancy_grid(msg)
        self.frame = msg.header.frame_id or "map"

    def on_people(self, msg: PoseArray) -> None:
        self.people = [pose_from_msg(p) for p in msg.poses]

    def on_plan(self, req: GetPlan.Request, res: GetPlan.Response) -> GetPlan.Response:
        if self.grid is None:
            self.get_logger().warn("no map yet")
            return res
        goal = pose_from_msg(req.goal)
        body = PlanRequest.from_dict(
            {
                "map": self.grid,
                "start": pose_from_msg(req.start),
                "goal": goal,
                "people": self.people,
                "output": "nav_msgs",
                "ros": {"frame_id": self.frame},
            }
        )
        answer = plan_api.sync_detailed(client=self.client, body=body)
        if answer.status_code != 200:
            self.get_logger().error(f"hplsv: {answer.status_code} {answer.content[:200]!r}")
            return res
        import json

        res.plan = path_from_response(json.loads(answer.content), MsgTypes)
        return res


def main() -> None:
    rclpy.init()
    rclpy.spin(HplsvPlanner())


if __name__ == "__main__":
    main()
