//! PNG figures like the paper's Figures 1 and 2: a plain A* path, the social cost map, and the
//! HPLSV path over it, drawn from plan responses.

use std::path::Path;

use crate::grid::Grid;
use crate::planner::{PlanRequest, PlanResponse, PlanService, PlannerKind};
use crate::scene::{DEFAULT_PERSON_RADIUS, Scene};

/// An RGB canvas.
pub struct Canvas {
    pub w: usize,
    pub h: usize,
    pub px: Vec<[u8; 3]>,
}

impl Canvas {
    fn new(w: usize, h: usize, bg: [u8; 3]) -> Self {
        Canvas {
            w,
            h,
            px: vec![bg; w * h],
        }
    }

    fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.w && (y as usize) < self.h {
            self.px[x as usize + y as usize * self.w] = c;
        }
    }

    fn disc(&mut self, cx: f64, cy: f64, r: f64, c: [u8; 3]) {
        let ri = r.ceil() as i64 + 1;
        for dy in -ri..=ri {
            for dx in -ri..=ri {
                if ((dx * dx + dy * dy) as f64) <= r * r {
                    self.set(cx as i64 + dx, cy as i64 + dy, c);
                }
            }
        }
    }

    fn line(&mut self, a: (f64, f64), b: (f64, f64), r: f64, c: [u8; 3]) {
        let n = ((b.0 - a.0).hypot(b.1 - a.1) * 2.0).ceil().max(1.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            self.disc(a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t, r, c);
        }
    }

    /// Places `other` at (x, y).
    fn blit(&mut self, other: &Canvas, x: usize, y: usize) {
        for j in 0..other.h {
            for i in 0..other.w {
                self.set((x + i) as i64, (y + j) as i64, other.px[i + j * other.w]);
            }
        }
    }

    pub fn write_png(&self, path: &Path) -> std::io::Result<()> {
        let file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let mut enc = png::Encoder::new(file, self.w as u32, self.h as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(std::io::Error::other)?;
        let data: Vec<u8> = self.px.iter().flatten().copied().collect();
        wr.write_image_data(&data).map_err(std::io::Error::other)
    }
}

const PATH: [u8; 3] = [40, 90, 230];
const PERSON: [u8; 3] = [245, 140, 30];
const START: [u8; 3] = [0, 200, 220];
const GOAL: [u8; 3] = [40, 180, 60];
const ZONE: [u8; 3] = [220, 40, 40];

/// One panel: the grid (obstacles dark), optionally the cost map (black = high, as in the
/// paper), the zone as red dots, people as orange arrows, start and goal, and a path.
pub fn panel(
    scene: &Scene,
    plan: &PlanResponse,
    cost: Option<&[f32]>,
    show_zone: bool,
    cell_px: usize,
) -> Canvas {
    let grid = Grid::build(scene.view(), DEFAULT_PERSON_RADIUS).expect("a planned scene is valid");
    let g = grid.geometry;
    let mut c = Canvas::new(g.width * cell_px, g.height * cell_px, [255, 255, 255]);
    let r = g.resolution;
    // world → pixel, with +y up
    let to_px = |x: f64, y: f64| -> (f64, f64) {
        (
            (x - g.origin.x) / r * cell_px as f64,
            (g.height as f64 - (y - g.origin.y) / r) * cell_px as f64,
        )
    };
    let obstacles = scene.map.data.as_deref();
    for j in 0..g.height {
        for i in 0..g.width {
            let k = i + j * g.width;
            let mut col = [255u8; 3];
            if let Some(cm) = cost {
                let v = (255.0 * (1.0 - cm[k].clamp(0.0, 1.0))) as u8;
                col = [v, v, v];
            }
            if obstacles.is_some_and(|d| d[k] >= crate::scene::OCCUPIED_THRESHOLD) {
                col = [60, 60, 60];
            }
            for py in 0..cell_px {
                for px in 0..cell_px {
                    c.set(
                        (i * cell_px + px) as i64,
                        ((g.height - 1 - j) * cell_px + py) as i64,
                        col,
                    );
                }
            }
        }
    }
    if cell_px >= 8 {
        for j in 0..=g.height {
            for x in 0..c.w {
                c.set(x as i64, (j * cell_px) as i64, [225, 225, 225]);
            }
        }
        for i in 0..=g.width {
            for y in 0..c.h {
                c.set((i * cell_px) as i64, y as i64, [225, 225, 225]);
            }
        }
    }
    if show_zone {
        let queue = crate::scenario::queue::Queue::new(
            nalgebra::Vector2::new(scene.goal.x, scene.goal.y),
            &scene.people,
            r,
            &Default::default(),
        );
        let gc = g.cell_at(scene.goal.x, scene.goal.y).expect("valid");
        for j in 0..g.height {
            for i in 0..g.width {
                if crate::scenario::violates_at(&g, &queue, gc, i, j) {
                    let p = g.center(i, j);
                    let (x, y) = to_px(p.x, p.y);
                    c.disc(x, y, (cell_px as f64 * 0.12).max(1.0), ZONE);
                }
            }
        }
    }
    for p in &plan.path {
        let (x, y) = to_px(p.x, p.y);
        c.disc(x, y, (cell_px as f64 * 0.18).max(1.0), PATH);
    }
    let pr = (0.25 / r * cell_px as f64).max(2.5);
    for p in &scene.people {
        let (x, y) = to_px(p.x, p.y);
        c.disc(x, y, pr, PERSON);
        let (tx, ty) = to_px(
            p.x + 0.5f64.max(r) * p.yaw.cos(),
            p.y + 0.5f64.max(r) * p.yaw.sin(),
        );
        c.line((x, y), (tx, ty), (pr * 0.35).max(1.0), PERSON);
    }
    let (sx, sy) = to_px(scene.start.x, scene.start.y);
    c.disc(sx, sy, pr, START);
    let (gx, gy) = to_px(scene.goal.x, scene.goal.y);
    c.disc(gx, gy, pr, GOAL);
    c
}

fn plan(
    svc: &PlanService,
    scene: &Scene,
    planner: PlannerKind,
    model: Option<&str>,
) -> Result<PlanResponse, String> {
    let mut req = PlanRequest::from_scene(scene.clone(), planner);
    req.model = model.map(str::to_string);
    req.include_cost_map = true;
    svc.plan(&req).map_err(|e| e.to_string())
}

/// Three panels side by side: (a) plain A*, (b) the HPLSV cost map, (c) the HPLSV path on it.
pub fn figure_row(
    svc: &PlanService,
    scene: &Scene,
    model: Option<&str>,
    cell_px: usize,
) -> Result<Canvas, String> {
    let a = plan(svc, scene, PlannerKind::Astar, None)?;
    let h = plan(svc, scene, PlannerKind::Hplsv, model)?;
    let cm = h.cost_map.as_ref().map(|m| m.data.as_slice());
    let pa = panel(scene, &a, None, true, cell_px);
    let mut empty = h.clone();
    empty.path.clear();
    let pb = panel(scene, &empty, cm, true, cell_px);
    let pc = panel(scene, &h, cm, false, cell_px);
    let gap = 12;
    let mut out = Canvas::new(pa.w * 3 + gap * 2, pa.h, [255, 255, 255]);
    out.blit(&pa, 0, 0);
    out.blit(&pb, pa.w + gap, 0);
    out.blit(&pc, 2 * (pa.w + gap), 0);
    Ok(out)
}

/// Writes fig1-demo.png (the paper's Figure 1), fig2a-100x100.png and fig2b-continuous.png.
pub fn write_figures(
    svc: &PlanService,
    model: Option<&str>,
    dir: &Path,
) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    let mut written = Vec::new();
    let mut demo = crate::scenes::demo_scene();
    demo.start = crate::scene::Pose {
        x: 15.5,
        y: 27.5,
        yaw: -std::f64::consts::FRAC_PI_2,
    };
    let up = std::f64::consts::FRAC_PI_2;
    let mut big = demo.clone();
    big.map.width = 100;
    big.map.height = 100;
    big.goal = crate::scene::Goal {
        x: 50.5,
        y: 50.5,
        yaw: None,
    };
    big.people = vec![
        crate::scene::Person {
            x: 50.5,
            y: 52.5,
            yaw: up,
            vx: 0.0,
            vy: 0.0,
            id: None,
        },
        crate::scene::Person {
            x: 50.5,
            y: 54.5,
            yaw: up,
            vx: 0.0,
            vy: 0.0,
            id: None,
        },
    ];
    big.start = crate::scene::Pose {
        x: 80.5,
        y: 90.5,
        yaw: 0.0,
    };
    let th = 0.9f64;
    let g = (2.5, 2.3);
    let cont = Scene {
        map: crate::scene::MapSpec {
            width: 30,
            height: 30,
            resolution: 0.2,
            origin: crate::scene::Origin::at(0.0, 0.0),
            data: None,
        },
        start: crate::scene::Pose {
            x: 5.2,
            y: 4.6,
            yaw: 0.0,
        },
        goal: crate::scene::Goal {
            x: g.0,
            y: g.1,
            yaw: None,
        },
        people: (1..=3)
            .map(|k| crate::scene::Person {
                x: g.0 + th.cos() * 0.9 * k as f64,
                y: g.1 + th.sin() * 0.9 * k as f64,
                yaw: th,
                vx: 0.0,
                vy: 0.0,
                id: None,
            })
            .collect(),
        allow_unknown: true,
    };
    for (name, scene, px) in [
        ("fig1-demo.png", &demo, 14),
        ("fig2a-100x100.png", &big, 5),
        ("fig2b-continuous.png", &cont, 14),
    ] {
        let fig = figure_row(svc, scene, model, px)?;
        fig.write_png(&dir.join(name))
            .map_err(|e| format!("cannot write {name}: {e}"))?;
        written.push(name.to_string());
    }
    Ok(written)
}
