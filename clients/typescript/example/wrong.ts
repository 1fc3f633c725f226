// Must NOT compile: if the package's types let these through, they type nothing.
import type { PlanRequest, TrainRequest } from "hplsv-client";
export const wrongPlanner: PlanRequest["planner"] = "dijkstra";
export const wrongConfig: TrainRequest = {
  scenario: "queue",
  config: { steps: "many" },
};
