// A program that uses the hplsv-client package as a user would: installed from its packed
// tarball into a project of its own (scripts/clients.sh), compiled with tsc --strict against the
// package's published types, and run against a real server started with an admin token.
import { createHplsvClient, trainingEvents, type PlanBatch, type PlanRequest, type TrainRequest } from "hplsv-client";

const base = process.env.HPLSV_URL ?? "http://localhost:8080";
const token = process.env.HPLSV_TOKEN;
const client = createHplsvClient(base);

function check(ok: boolean, what: string): void {
  if (!ok) throw new Error(`check failed: ${what}`);
}

const plan: PlanRequest = {
  map: { width: 30, height: 30, resolution: 1.0, origin: [0, 0, 0] },
  start: { x: 2.5, y: 2.5, yaw: 0 },
  goal: { x: 15.5, y: 15.5 },
  people: [
    { x: 15.5, y: 17.5, yaw: 1.57 },
    { x: 15.5, y: 19.5, yaw: 1.57 },
  ],
  planner: "oracle",
  output: "nav_msgs",
  include_cost_map: true,
  ros: { frame_id: "map", costmap: true },
};

const { data, error } = await client.POST("/v1/plan", { body: plan });
check(error === undefined && data !== undefined, `plan answered: ${JSON.stringify(error)}`);
check(data!.found, "the plan found a path");
const poses = data!.nav_msgs!.path.poses;
check(poses[0].pose.position.x === 2.5, "the first pose is the start pose");
const grid = data!.nav_msgs!.occupancy_grid!;
check(grid.info.width === 30 && grid.data.length === 900, "the grid is the map's size");
check(grid.data.every((v) => v >= -1 && v <= 100), "OccupancyGrid data is int8 -1..100");
const costmap = data!.nav_msgs!.costmap!;
check(costmap.metadata.size_x === 30 && costmap.data.length === 900, "the nav2_msgs/Costmap is the map's size");

// a batch: the scene once, each planner's options; items in order
const batch: PlanBatch = {
  map: plan.map,
  start: plan.start,
  goal: plan.goal,
  people: plan.people,
  plans: [{ planner: "astar" }, { planner: "oracle", params: { w: 50 } }],
};
const compared = await client.POST("/v1/plan/batch", { body: batch });
// the JSON answer (the 200 may also be the application/x-ndjson stream, asked for by Accept)
const items = compared.data && "plans" in compared.data ? compared.data.plans : [];
check(items.length === 2, `the batch answered both plans: ${JSON.stringify(compared.error)}`);
check(items[1].planner === "oracle" && items[1].plan?.params.w === 50, "the items are in order, each with its options");
const badBatch = await client.POST("/v1/plan/batch", { body: { ...batch, plans: [] } });
check(badBatch.response.status === 422 && badBatch.error?.field === "plans", "an empty batch is a 422 naming plans");

// an error is a typed problem
const bad = await client.POST("/v1/plan", {
  body: { ...plan, map: { width: 30, height: 30, resolution: 0 } },
});
check(bad.response.status === 422 && bad.error?.field === "map.resolution", "422 names the field");

// the README's training request type-checks: the config is typed, not Record<string, never>
const train: TrainRequest = {
  scenario: "queue",
  config: { steps: 300, scenes: { cells: [12, 20] }, dqn: { hidden: [16], warmup: 100, buffer: 1000 } },
};
check(train.config?.steps === 300, "config.steps is a number");

// writes and the list of jobs need the token; the client sends it on every request
const anonymous = await client.POST("/v1/train", { body: train });
check(anonymous.response.status === 401, `training without the token is a 401: ${anonymous.response.status}`);
const admin = createHplsvClient(base, { token });
const started = await admin.POST("/v1/train", { body: train });
check(started.response.status === 202 && started.data !== undefined, `training started: ${JSON.stringify(started.error)}`);
const job = started.data!.id;
check((await client.GET("/v1/train")).response.status === 401, "the list of jobs needs the token");
const jobs = await admin.GET("/v1/train");
check(jobs.data?.jobs.some((j) => j.id === job) === true, "the job is listed for the admin");
const states: string[] = [];
for await (const status of trainingEvents(base, job)) states.push(status.state);
check(states.length >= 2 && states[states.length - 1] === "succeeded", `the stream ends with the job: ${states}`);

const models = await client.GET("/v1/models");
check(models.data !== undefined, "models listed");
for (const m of models.data!.models) {
  const rows = m.card.evaluation?.rows ?? [];
  for (const r of rows) check(typeof r.cut_pct === "number", "evaluation rows are typed");
}
check((models.data!.models.length ?? 0) > 0, "at least one model is checked");

const metrics = await fetch(`${base}/metrics`);
check((await metrics.text()).includes("hplsv_plans_total"), "metrics are served");
console.log(`typescript client: ${poses.length} poses, ${models.data!.models.length} models checked`);
