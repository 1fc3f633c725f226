// Must NOT compile: if the generated types let these through, they type nothing.
import type { components } from "../generated/api.d.ts";
type PlanRequest = components["schemas"]["PlanRequest"];
export const wrongPlanner: PlanRequest["planner"] = "dijkstra";
export const wrongConfig: components["schemas"]["TrainRequest"] = {
  scenario: "queue",
  config: { steps: "many" },
};
