//! A response's fields mean what their names say, on Nav2's own maps through the router:
//! `length_m` is the path's length in metres (not the search's travel cost, which is
//! `travel_cost`), and `cost_map.people_cells` lists only cells people block (not the cells a
//! wall's inflation blocks).

mod common;

use hplsv::http::HttpConfig;
use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::Limits;
use serde_json::{Value, json};

fn nav2_map(name: &str) -> Value {
    let yaml = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("examples/maps/nav2/{name}.yaml"));
    serde_json::to_value(hplsv::mapio::load(&yaml, 1 << 24).expect("the nav2 map loads")).unwrap()
}

fn app() -> axum::Router {
    common::local_app(common::state_with(
        ModelRegistry::empty(Runtime::Unavailable("not needed".into())),
        Limits::default(),
        HttpConfig::default(),
    ))
}

async fn plan(body: &Value) -> Value {
    let (status, _, bytes) = common::send(&app(), "POST", "/v1/plan", Some(body), None).await;
    let v: Value = serde_json::from_slice(&bytes).unwrap();
    assert_eq!(status, 200, "{v}");
    v
}

/// On tb3_sandbox with the default robot, the path runs beside walls, where each move costs up
/// to 3× its length: `length_m` is still the metres driven (the sum of the segments), and the
/// travel cost is its own field, larger, and all of a plain A*'s `cost`.
#[tokio::test]
async fn length_m_is_metres_and_the_travel_cost_is_its_own_field() {
    let body = json!({
        "map": nav2_map("tb3_sandbox"),
        "start": {"x": -2.0, "y": -0.5, "yaw": 0.0}, "goal": {"x": 1.5, "y": 0.5},
        "planner": "astar",
    });
    let v = plan(&body).await;
    assert_eq!(v["found"], true, "{v}");
    let path = v["path"].as_array().unwrap();
    assert!(path.len() > 10);
    let metres = common::path_length(path);
    let length = v["length_m"].as_f64().unwrap();
    assert!((length - metres).abs() < 1e-3, "{length} vs {metres}");
    let travel = v["travel_cost"].as_f64().unwrap();
    assert!(
        travel > length * 1.05,
        "the walls' inflation prices the path above its length: {travel} vs {length}"
    );
    // no social cost: the objective is the travel cost
    assert!((v["cost"].as_f64().unwrap() - travel).abs() < 1e-9);
    // the straight line is a lower bound on metres, not on the old figure alone
    assert!(length >= (3.5f64).hypot(1.0) - 0.2);
    // the suite's own check saw this plan
    assert_eq!(common::check_plans(&v), 1);
}

/// A reverse move counts its metres once (the search prices it `reverse_penalty` times).
#[tokio::test]
async fn a_reverse_move_is_its_length_not_its_penalty() {
    // facing away from a goal 1 m behind, with turning dear: the robot backs up
    let body = json!({
        "map": {"width": 20, "height": 5, "resolution": 0.25, "origin": {"x": 0.0, "y": 0.0}},
        "start": {"x": 3.125, "y": 0.625, "yaw": 0.0}, "goal": {"x": 2.125, "y": 0.625},
        "planner": "astar",
        "params": {"robot_radius": 0.0, "inflation_radius": 0.0, "turn_cost": 10.0},
    });
    let v = plan(&body).await;
    assert_eq!(v["found"], true, "{v}");
    assert!((v["length_m"].as_f64().unwrap() - 1.0).abs() < 1e-9, "{v}");
    assert!(
        (v["travel_cost"].as_f64().unwrap() - 3.0).abs() < 1e-9,
        "{v}"
    );
}

/// With nobody on the map, no cell is a person's, however many the walls' inflation blocks;
/// with one person, the listed cells are theirs: within their radius and the robot's of them,
/// and free before they stood there.
#[tokio::test]
async fn people_cells_are_only_the_cells_people_block() {
    let map = nav2_map("tb3_sandbox");
    let mut body = json!({
        "map": map,
        "start": {"x": -2.0, "y": -0.5, "yaw": 0.0}, "goal": {"x": 1.5, "y": 0.5},
        "planner": "astar", "include_cost_map": true, "output": "nav_msgs",
    });
    let empty = plan(&body).await;
    let listed = empty["cost_map"]["people_cells"].as_array().unwrap().len();
    assert_eq!(
        listed, 0,
        "nobody stands here, yet {listed} cells are listed"
    );
    // the walls' inflation does block cells the map leaves free (what was listed before)
    let lethal = empty["nav_msgs"]["occupancy_grid"]["data"]
        .as_array()
        .expect("the occupancy grid")
        .iter()
        .filter(|c| c.as_i64().unwrap() >= 99)
        .count();
    let occupied = map["data"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c.as_i64().unwrap() >= 65)
        .count();
    assert!(
        lethal > occupied,
        "inflation blocks free cells: {lethal} vs {occupied}"
    );

    let person = (0.0, 1.0);
    body["people"] = json!([{"x": person.0, "y": person.1, "yaw": 0.0}]);
    let one = plan(&body).await;
    let cells: Vec<u64> = serde_json::from_value(one["cost_map"]["people_cells"].clone()).unwrap();
    assert!(!cells.is_empty(), "the person blocks cells");
    let (w, res) = (
        map["width"].as_u64().unwrap(),
        map["resolution"].as_f64().unwrap(),
    );
    let (ox, oy) = (
        map["origin"]["x"].as_f64().unwrap(),
        map["origin"]["y"].as_f64().unwrap(),
    );
    let reach = one["params"]["person_radius"].as_f64().unwrap()
        + one["params"]["robot_radius"].as_f64().unwrap()
        + res;
    let before = empty["nav_msgs"]["occupancy_grid"]["data"]
        .as_array()
        .unwrap();
    for &k in &cells {
        let (x, y) = (
            ox + ((k % w) as f64 + 0.5) * res,
            oy + ((k / w) as f64 + 0.5) * res,
        );
        assert!(
            (x - person.0).hypot(y - person.1) <= reach,
            "cell {k} is beyond the person's reach"
        );
        assert!(
            before[k as usize].as_i64().unwrap() < 99,
            "cell {k} was blocked before the person came"
        );
    }
}
