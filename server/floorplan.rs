//! A seeded generator of building floors (corridors, rooms with doors, open-plan areas with
//! desks and pillars) and the tiling of a map to a building's size: the large maps the search
//! is measured on (`cargo bench --bench maps -- floor`), which no recording provides.

use rand::{Rng, SeedableRng, rngs::StdRng};

use crate::scene::{MapSpec, Origin};

/// Occupancy of a wall, desk or pillar cell (Nav2's "occupied").
const OCCUPIED: i8 = 100;

/// A raster being drawn on, in metres.
struct Canvas {
    width: usize,
    height: usize,
    resolution: f64,
    data: Vec<i8>,
}

impl Canvas {
    /// Fills the rectangle [x0, x1) × [y0, y1) (metres) with `v`.
    fn rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, v: i8) {
        let c = |x: f64, n: usize| ((x / self.resolution).round().max(0.0) as usize).min(n);
        let (i0, i1) = (c(x0.min(x1), self.width), c(x0.max(x1), self.width));
        let (j0, j1) = (c(y0.min(y1), self.height), c(y0.max(y1), self.height));
        for j in j0..j1 {
            self.data[j * self.width + i0..j * self.width + i1].fill(v);
        }
    }
}

/// Positions from `from` to `to` a random `lo..hi` apart (the last gap may be shorter).
fn cuts(rng: &mut StdRng, from: f64, to: f64, lo: f64, hi: f64) -> Vec<f64> {
    let mut v = vec![from];
    let mut x = from;
    while x + lo < to {
        x = (x + rng.random_range(lo..hi)).min(to);
        v.push(x);
    }
    if *v.last().unwrap_or(&from) < to {
        v.push(to);
    }
    v
}

/// An office floor of `width` × `height` cells of `resolution` metres, drawn from `seed`:
/// an outer wall, a grid of 2 m corridors 10–15 m apart one way and 14–22 m the other, and
/// between them blocks of rooms 3–6 m wide, each with a 1 m door onto a corridor (and one room
/// in three a second door into its neighbour), or open-plan blocks of desks and pillars. Every
/// room can be reached from every corridor. The same seed gives the same floor.
pub fn office(seed: u64, width: usize, height: usize, resolution: f64) -> MapSpec {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut c = Canvas {
        width,
        height,
        resolution,
        data: vec![0; width * height],
    };
    let (w_m, h_m) = (width as f64 * resolution, height as f64 * resolution);
    let wall = 0.15;
    let corridor = 2.0;
    // the outer wall
    c.rect(0.0, 0.0, w_m, 0.3, OCCUPIED);
    c.rect(0.0, h_m - 0.3, w_m, h_m, OCCUPIED);
    c.rect(0.0, 0.0, 0.3, h_m, OCCUPIED);
    c.rect(w_m - 0.3, 0.0, w_m, h_m, OCCUPIED);
    // corridor centre lines; blocks lie between consecutive ones
    let xs = cuts(&mut rng, 0.3 + corridor, w_m - 0.3 - corridor, 14.0, 22.0);
    let ys = cuts(&mut rng, 0.3 + corridor, h_m - 0.3 - corridor, 10.0, 15.0);
    for bx in xs.windows(2) {
        for by in ys.windows(2) {
            // the block inside the corridors round it (half a corridor each side)
            let (x0, x1) = (bx[0] + corridor / 2.0, bx[1] - corridor / 2.0);
            let (y0, y1) = (by[0] + corridor / 2.0, by[1] - corridor / 2.0);
            if x1 - x0 < 3.0 || y1 - y0 < 3.0 {
                continue;
            }
            if rng.random_bool(0.25) {
                open_plan(&mut c, &mut rng, (x0, y0, x1, y1));
            } else {
                rooms(&mut c, &mut rng, (x0, y0, x1, y1), wall);
            }
        }
    }
    MapSpec {
        width: width as u32,
        height: height as u32,
        resolution,
        origin: Origin::at(0.0, 0.0),
        data: Some(c.data),
    }
}

/// A block split into two rows of rooms (back to back along its middle), each room's door on
/// the corridor side.
fn rooms(c: &mut Canvas, rng: &mut StdRng, (x0, y0, x1, y1): (f64, f64, f64, f64), wall: f64) {
    let ym = (y0 + y1) / 2.0;
    // the block's outline and its middle wall
    c.rect(x0, y0, x1, y0 + wall, OCCUPIED);
    c.rect(x0, y1 - wall, x1, y1, OCCUPIED);
    c.rect(x0, y0, x0 + wall, y1, OCCUPIED);
    c.rect(x1 - wall, y0, x1, y1, OCCUPIED);
    c.rect(x0, ym - wall / 2.0, x1, ym + wall / 2.0, OCCUPIED);
    for (ya, yb, door_y) in [(y0, ym, y0), (ym, y1, y1 - wall)] {
        let walls = cuts(rng, x0, x1, 3.0, 6.0);
        for (k, room) in walls.windows(2).enumerate() {
            let (ra, rb) = (room[0], room[1]);
            if k > 0 {
                c.rect(ra - wall / 2.0, ya, ra + wall / 2.0, yb, OCCUPIED);
            }
            // the door onto the corridor, 1 m wide, somewhere along the room
            let span = (rb - ra - 1.6).max(0.0);
            let d = ra + 0.3 + rng.random_range(0.0..=span);
            c.rect(d, door_y - 0.01, d + 1.0, door_y + wall + 0.01, 0);
            // one room in three opens into the next one too
            if k > 0 && rng.random_bool(0.33) {
                let dy = ya + 0.5 + rng.random_range(0.0..=((yb - ya) - 2.0).max(0.0));
                c.rect(ra - wall, dy, ra + wall, dy + 1.0, 0);
            }
        }
    }
}

/// An open-plan block: no inner walls, rows of desks with aisles, a pillar here and there.
fn open_plan(c: &mut Canvas, rng: &mut StdRng, (x0, y0, x1, y1): (f64, f64, f64, f64)) {
    let mut y = y0 + 1.5;
    while y + 0.8 < y1 - 1.5 {
        let mut x = x0 + 1.5;
        while x + 1.6 < x1 - 1.5 {
            if rng.random_bool(0.8) {
                c.rect(x, y, x + 1.6, y + 0.8, OCCUPIED);
            }
            x += 1.6 + rng.random_range(0.9..1.6);
        }
        y += 0.8 + rng.random_range(1.2..2.0);
    }
    for _ in 0..((x1 - x0) * (y1 - y0) / 60.0) as usize {
        let (px, py) = (rng.random_range(x0..x1), rng.random_range(y0..y1));
        c.rect(px, py, px + 0.4, py + 0.4, OCCUPIED);
    }
}

/// `map` repeated to `width` × `height` cells (its copies side by side from the lower left,
/// the last cut off): a building-sized map made of a real one's rooms and aisles.
pub fn tile(map: &MapSpec, width: usize, height: usize) -> MapSpec {
    let (mw, mh) = (map.width as usize, map.height as usize);
    let data = map.data.as_ref().map(|d| {
        let mut out = vec![0i8; width * height];
        for j in 0..height {
            let row = &d[(j % mh) * mw..(j % mh + 1) * mw];
            for (i, v) in out[j * width..(j + 1) * width].iter_mut().enumerate() {
                *v = row[i % mw];
            }
        }
        out
    });
    MapSpec {
        width: width as u32,
        height: height as u32,
        resolution: map.resolution,
        origin: map.origin,
        data,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_draws_the_same_floor_and_another_seed_another() {
        let a = office(7, 400, 300, 0.05);
        assert_eq!(a, office(7, 400, 300, 0.05));
        assert_ne!(a.data, office(8, 400, 300, 0.05).data);
        let d = a.data.as_ref().unwrap();
        let occupied = d.iter().filter(|&&v| v == OCCUPIED).count();
        // walls, not a solid block nor an empty floor
        assert!(
            occupied > d.len() / 50 && occupied < d.len() / 2,
            "{occupied}"
        );
    }

    #[test]
    fn every_free_cell_of_a_floor_is_one_building() {
        // rooms open onto corridors: the free cells (for a point robot) form one component,
        // but for specks between walls drawn close together
        let m = office(3, 800, 600, 0.05);
        let geo = crate::grid::Geometry::of(&m);
        let d = m.data.as_ref().unwrap();
        let grid =
            crate::grid::Grid::from_blocked(geo, d.iter().map(|&v| v >= 65).collect::<Vec<_>>());
        let label = crate::heuristic::components(&grid);
        let mut sizes = std::collections::HashMap::<u32, usize>::new();
        for &l in label.iter().filter(|&&l| l != 0) {
            *sizes.entry(l).or_default() += 1;
        }
        let free = sizes.values().sum::<usize>();
        let biggest = sizes.values().max().copied().unwrap_or(0);
        assert!(biggest as f64 > 0.99 * free as f64, "{biggest} of {free}");
    }

    #[test]
    fn a_tiled_map_repeats_its_cells() {
        let m = MapSpec {
            width: 3,
            height: 2,
            resolution: 0.1,
            origin: Origin::at(0.0, 0.0),
            data: Some(vec![0, 100, 0, -1, 0, 0]),
        };
        let t = tile(&m, 7, 5);
        let d = t.data.unwrap();
        assert_eq!(d.len(), 35);
        for j in 0..5 {
            for i in 0..7 {
                assert_eq!(d[j * 7 + i], m.data.as_ref().unwrap()[(j % 2) * 3 + i % 3]);
            }
        }
    }
}
