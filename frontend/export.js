// The plans on screen as files a ROS user reads: nav_msgs/Path JSON (one per planner) and a
// CSV of every pose with its time.

/** geometry_msgs/Quaternion of a yaw about z. */
export function quaternion(yaw) {
  return { x: 0, y: 0, z: Math.sin(yaw / 2), w: Math.cos(yaw / 2) };
}

/** A plan's path as a nav_msgs/Path in `frame` (the poses' stamps are the plan's times from
 * `stampS`, seconds since the epoch, as the plan's own nav_msgs output stamps them). */
export function navPath(plan, frame = 'map', stampS = 0) {
  const stamp = (t) => {
    const s = stampS + t;
    const sec = Math.floor(s);
    return { sec, nanosec: Math.round((s - sec) * 1e9) };
  };
  const times = plan.times || [];
  return {
    header: { stamp: stamp(0), frame_id: frame },
    poses: plan.path.map((p, k) => ({
      header: { stamp: stamp(times[k] || 0), frame_id: frame },
      pose: { position: { x: p.x, y: p.y, z: 0 }, orientation: quaternion(p.yaw) },
    })),
  };
}

/** Every found plan as `{planner: nav_msgs/Path}`. */
export function navPaths(plans, frame = 'map', stampS = 0) {
  const out = {};
  for (const [name, r] of Object.entries(plans)) if (r && r.found) out[name] = navPath(r, frame, stampS);
  return out;
}

/** One CSV row a pose: planner, index, x, y, yaw (rad), t (s from the start). */
export function plansCsv(plans) {
  const rows = ['planner,index,x,y,yaw,t'];
  for (const [name, r] of Object.entries(plans)) {
    if (!r || !r.found) continue;
    r.path.forEach((p, k) => rows.push([name, k, p.x, p.y, p.yaw, (r.times || [])[k] ?? ''].join(',')));
  }
  return `${rows.join('\n')}\n`;
}

/** Saves `text` as a file named `name`. */
export function download(name, text, type) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
