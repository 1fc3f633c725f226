//! The robot's footprint on the grid, Nav2's way: a cell within `robot_radius` of an obstacle or
//! a person is lethal, and beyond it a cost decays exponentially out to `inflation_radius`
//! (nav2_costmap_2d's InflationLayer::computeCost), in Nav2's 0..=254 cost values.

use crate::geometry::Geometry;

/// Nav2's cost values (nav2_costmap_2d/cost_values.hpp).
pub const FREE: u8 = 0;
pub const INSCRIBED: u8 = 253;
pub const LETHAL: u8 = 254;

/// Default robot radius, metres: a TurtleBot3-sized indoor robot (Nav2 bringup's 0.22).
pub const DEFAULT_ROBOT_RADIUS: f64 = 0.22;
/// Default inflation radius, metres (Nav2's inflation layer default, 0.55).
pub const DEFAULT_INFLATION_RADIUS: f64 = 0.55;
/// Default exponential decay of the inflation cost, 1/m (Nav2 bringup's 3.0).
pub const DEFAULT_COST_SCALING_FACTOR: f64 = 3.0;

/// The robot's circular footprint and the inflation around what it must not touch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    /// A cell whose centre is within this distance of an obstacle cell's centre is lethal, m.
    pub robot_radius: f64,
    /// Cells farther than this from every obstacle cost nothing, m.
    pub inflation_radius: f64,
    /// Decay of the cost beyond `robot_radius`, 1/m.
    pub cost_scaling_factor: f64,
}

impl Default for Footprint {
    fn default() -> Self {
        Footprint {
            robot_radius: DEFAULT_ROBOT_RADIUS,
            inflation_radius: DEFAULT_INFLATION_RADIUS,
            cost_scaling_factor: DEFAULT_COST_SCALING_FACTOR,
        }
    }
}

impl Footprint {
    /// The paper's point robot: only obstacle cells themselves are blocked, nothing is inflated.
    /// The trainer's environment and the evaluation sets use it (see docs/results.md).
    pub const POINT: Footprint = Footprint {
        robot_radius: 0.0,
        inflation_radius: 0.0,
        cost_scaling_factor: DEFAULT_COST_SCALING_FACTOR,
    };

    /// Nav2's cost of a cell whose centre is `d` metres from the nearest obstacle cell centre:
    /// lethal at 0, inscribed (here: lethal too, the footprint is a circle) within the robot
    /// radius, then (253 − 1)·exp(−factor·(d − robot_radius)) out to the inflation radius.
    #[inline]
    pub fn cost_at(&self, d: f64) -> u8 {
        if d <= 0.0 {
            LETHAL
        } else if d <= self.robot_radius {
            INSCRIBED
        } else if d > self.inflation_radius {
            FREE
        } else {
            let f = (-self.cost_scaling_factor * (d - self.robot_radius)).exp();
            ((INSCRIBED - 1) as f64 * f) as u8
        }
    }

    /// How far from an obstacle any cost reaches, metres.
    pub fn reach(&self) -> f64 {
        self.robot_radius.max(self.inflation_radius)
    }
}

/// Whether a cost blocks the robot: lethal, or inscribed (its circle would touch an obstacle).
#[inline]
pub fn blocks(cost: u8) -> bool {
    cost >= INSCRIBED
}

/// 1-D squared Euclidean distance transform of `f` (Felzenszwalb & Huttenlocher, 2012) into
/// `d`: the lower envelope of the parabolas rooted at the finite entries. `v` holds the sites,
/// `z` the boundaries between them.
fn edt_1d(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let mut k: isize = -1;
    for (q, &fq) in f.iter().enumerate() {
        if !fq.is_finite() {
            continue;
        }
        loop {
            if k < 0 {
                k = 0;
                v[0] = q;
                z[0] = f64::NEG_INFINITY;
                z[1] = f64::INFINITY;
                break;
            }
            let p = v[k as usize];
            let s = ((fq + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q - p) as f64);
            if s <= z[k as usize] {
                k -= 1;
                continue;
            }
            k += 1;
            let ku = k as usize;
            v[ku] = q;
            z[ku] = s;
            z[ku + 1] = f64::INFINITY;
            break;
        }
    }
    if k < 0 {
        d.iter_mut().for_each(|x| *x = f64::INFINITY);
        return;
    }
    let mut k = 0usize;
    for (q, out) in d.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let dq = q as f64 - v[k] as f64;
        *out = dq * dq + f[v[k]];
    }
}

/// The squared distance, in cells², from every cell centre to the nearest cell for which
/// `obstacle` is true (infinite when there is none). Exact, O(cells).
pub fn squared_distance(width: usize, height: usize, obstacle: &[bool]) -> Vec<f64> {
    assert_eq!(obstacle.len(), width * height);
    let n = width.max(height);
    let (mut f, mut d) = (vec![0.0; n], vec![0.0; n]);
    let (mut v, mut z) = (vec![0usize; n], vec![0.0; n + 1]);
    let mut out: Vec<f64> = obstacle
        .iter()
        .map(|&o| if o { 0.0 } else { f64::INFINITY })
        .collect();
    // columns, then rows
    for i in 0..width {
        for j in 0..height {
            f[j] = out[i + j * width];
        }
        edt_1d(&f[..height], &mut d[..height], &mut v, &mut z);
        for j in 0..height {
            out[i + j * width] = d[j];
        }
    }
    for j in 0..height {
        let row = &mut out[j * width..(j + 1) * width];
        f[..width].copy_from_slice(row);
        edt_1d(&f[..width], &mut d[..width], &mut v, &mut z);
        row.copy_from_slice(&d[..width]);
    }
    out
}

/// The inflated static layer of a map: each cell's Nav2 cost from the map's obstacles alone.
/// Built once per (map, footprint) and shared by every plan on that map.
#[derive(Debug, Clone)]
pub struct StaticLayer {
    pub cost: Vec<u8>,
}

impl StaticLayer {
    /// Inflates `obstacle` (the map's blocking cells) for `footprint`.
    pub fn build(geo: &Geometry, obstacle: &[bool], footprint: &Footprint) -> StaticLayer {
        let cost = if footprint.reach() <= 0.0 {
            obstacle
                .iter()
                .map(|&o| if o { LETHAL } else { FREE })
                .collect()
        } else {
            let r = geo.resolution;
            squared_distance(geo.width, geo.height, obstacle)
                .into_iter()
                .map(|d2| footprint.cost_at(d2.sqrt() * r))
                .collect()
        };
        StaticLayer { cost }
    }

    /// Nav2 costs taken as they are (a costmap inflated already, e.g. Nav2's global costmap):
    /// NO_INFORMATION (255) is free with `allow_unknown` and lethal without, as Nav2's planners
    /// read it; every other value is its own cost.
    pub fn from_nav2(costs: &[u8], allow_unknown: bool) -> StaticLayer {
        StaticLayer {
            cost: costs
                .iter()
                .map(|&c| match c {
                    255 if allow_unknown => FREE,
                    255 => LETHAL,
                    c => c,
                })
                .collect(),
        }
    }
}

/// Marks a person, a disk of `person_radius` at `(x, y)`, on `cost`: lethal within
/// person_radius + robot_radius of its centre, inflated beyond that as an obstacle's edge would
/// be. Each cell keeps the higher of its cost and the person's. `skip` (the goal cell) is left
/// as it is: a robot joining a queue may stand next to its last member.
///
/// `start`, the robot's cell: a person who stands (or has stepped) within the robot's reach
/// of it does not wall the robot in. Every cell at least as far from them as the start is
/// capped at the highest cost a robot may cross (`INSCRIBED − 1`), so the first moves lead
/// away from them, priced as the nearest inflation is; the cells nearer them stay lethal. A
/// robot among people is then never without a plan for having been approached.
/// Whether a person standing at `person` leaves no room for the robot at `point`: the robot
/// there would overlap them (the cost [`stamp_person`] gives it blocks). A goal they take is
/// occupied, whatever the map says.
pub fn person_blocks(
    footprint: &Footprint,
    person_radius: f64,
    person: (f64, f64),
    point: (f64, f64),
) -> bool {
    let d = ((person.0 - point.0).powi(2) + (person.1 - point.1).powi(2)).sqrt();
    d <= person_radius || blocks(footprint.cost_at(d - person_radius))
}

/// The cells (columns, rows) a person's stamp may touch: every cell within the robot's reach
/// of their disk, clipped to the map (empty ranges off it).
pub fn person_reach(
    geo: &Geometry,
    footprint: &Footprint,
    person_radius: f64,
    (x, y): (f64, f64),
) -> (std::ops::RangeInclusive<i64>, std::ops::RangeInclusive<i64>) {
    let r = geo.resolution;
    let reach = ((person_radius + footprint.reach()) / r).ceil() as i64 + 1;
    let ci = ((x - geo.origin.x) / r).floor() as i64;
    let cj = ((y - geo.origin.y) / r).floor() as i64;
    (
        (ci - reach).max(0)..=(ci + reach).min(geo.width as i64 - 1),
        (cj - reach).max(0)..=(cj + reach).min(geo.height as i64 - 1),
    )
}

pub fn stamp_person(
    geo: &Geometry,
    cost: &mut [u8],
    footprint: &Footprint,
    person_radius: f64,
    (x, y): (f64, f64),
    skip: Option<usize>,
    start: Option<(usize, usize)>,
) {
    let r = geo.resolution;
    let ci = ((x - geo.origin.x) / r).floor() as i64;
    let cj = ((y - geo.origin.y) / r).floor() as i64;
    let centre = crate::geometry::Vec2::new(x, y);
    let cost_of = |i: i64, j: i64, d: f64| {
        // the person's own cell and every cell within its radius is the obstacle itself
        if (i, j) == (ci, cj) || d <= person_radius {
            LETHAL
        } else {
            footprint.cost_at(d - person_radius)
        }
    };
    // how far from the person the robot starts, when they would block its start
    let start_inside = start.and_then(|(si, sj)| {
        let d = (geo.center(si, sj) - centre).norm();
        blocks(cost_of(si as i64, sj as i64, d)).then_some(d)
    });
    let (is, js) = person_reach(geo, footprint, person_radius, (x, y));
    for j in js {
        for i in is.clone() {
            let k = geo.index(i as usize, j as usize);
            if Some(k) == skip {
                continue;
            }
            let d = (geo.center(i as usize, j as usize) - centre).norm();
            let mut c = cost_of(i, j, d);
            if start_inside.is_some_and(|ds| d >= ds - 1e-9) {
                c = c.min(INSCRIBED - 1);
            }
            if c > cost[k] {
                cost[k] = c;
            }
        }
    }
}
