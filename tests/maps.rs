//! ROS maps in and out: the map_server loader against map_io's rules, the map store (also two
//! stores on one directory), `PUT/GET/DELETE /v1/maps`, scenes naming a stored map, the
//! `nav_msgs` output, and `hplsv plan --map`.

mod common;

use axum::http::StatusCode;
use hplsv::http::HttpConfig;
use hplsv::mapio::{MapIoError, MapMeta};
use hplsv::maps::MapStore;
use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::Limits;
use serde_json::{Value, json};

const YAML: &str = "image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

/// A binary PGM of `w`×`h` grey levels, top row first.
fn pgm(w: usize, h: usize, px: &[u8]) -> Vec<u8> {
    assert_eq!(px.len(), w * h);
    let mut b = format!("P5\n# test\n{w} {h}\n255\n").into_bytes();
    b.extend_from_slice(px);
    b
}

/// An 8-bit PNG of the given colour type, top row first.
fn png(w: u32, h: u32, color: png::ColorType, px: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(color);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(px).unwrap();
    out
}

fn meta(yaml: &str) -> MapMeta {
    MapMeta::parse(yaml).unwrap()
}

#[test]
fn trinary_thresholds_and_the_bottom_row_first_flip() {
    // map_saver's levels: 254 free, 0 occupied, 205 unknown; occ = 1 - shade
    let img = pgm(3, 2, &[254, 0, 205, 0, 254, 254]);
    let m = meta(YAML).decode(&img, 100).unwrap();
    assert_eq!((m.width, m.height, m.resolution), (3, 2, 0.5));
    assert_eq!((m.origin.x, m.origin.y, m.origin.yaw), (-1.0, 2.0, None));
    // the image's top row is the map's top (second) row
    assert_eq!(m.data.unwrap(), vec![100, 0, 0, 0, 100, -1]);
}

#[test]
fn each_mode_and_negate_reads_pixels_as_map_io_does() {
    // shade s = v/255; occ = 1 - s (negate 0) or s (negate 1)
    let levels = [0u8, 51, 128, 204, 255];
    // (yaml changes, expected per level)
    let cases: &[(&str, [i8; 5])] = &[
        // trinary: occ 1, .8, .498, .2, 0 → occupied, occupied, unknown, unknown (.2 ≥ .196), free
        ("", [100, 100, -1, -1, 0]),
        // negate: occ 0, .2, .502, .8, 1
        ("negate: 1", [0, -1, -1, 100, 100]),
        // scale: between the thresholds scaled to 0..100 (rint), outside as trinary
        (
            "mode: scale",
            [
                100,
                100,
                ((1.0 - 128.0 / 255.0 - 0.196) / (0.65 - 0.196) * 100.0_f64).round_ties_even()
                    as i8,
                ((1.0 - 204.0 / 255.0 - 0.196) / (0.65 - 0.196) * 100.0_f64).round_ties_even()
                    as i8,
                0,
            ],
        ),
        // raw: the value itself when 0..100, else unknown
        ("mode: raw", [0, 51, -1, -1, -1]),
    ];
    for (change, want) in cases {
        let yaml = if change.is_empty() {
            YAML.to_string()
        } else {
            let key = change.split(':').next().unwrap();
            let kept: String = YAML
                .lines()
                .filter(|l| !l.starts_with(key))
                .map(|l| format!("{l}\n"))
                .collect();
            format!("{kept}{change}\n")
        };
        let m = meta(&yaml).decode(&pgm(5, 1, &levels), 100).unwrap();
        assert_eq!(&m.data.unwrap()[..], &want[..], "{change:?}");
    }
}

#[test]
fn png_grey_colour_and_alpha_follow_map_io() {
    // colour: the channels' mean is the shade
    let rgb = png(2, 1, png::ColorType::Rgb, &[255, 255, 255, 0, 0, 30]);
    let m = meta(YAML).decode(&rgb, 100).unwrap();
    assert_eq!(m.data.unwrap(), vec![0, 100]);
    // trinary averages alpha in: a transparent white pixel is shade 0.75, occ 0.25 → unknown
    let ga = png(2, 1, png::ColorType::GrayscaleAlpha, &[255, 0, 255, 255]);
    assert_eq!(
        meta(YAML).decode(&ga, 100).unwrap().data.unwrap(),
        vec![-1, 0]
    );
    // scale: any transparency is unknown
    let scale = format!("{YAML}mode: scale\n");
    let ga = png(2, 1, png::ColorType::GrayscaleAlpha, &[255, 254, 255, 255]);
    assert_eq!(
        meta(&scale).decode(&ga, 100).unwrap().data.unwrap(),
        vec![-1, 0]
    );
}

#[test]
fn bad_metadata_names_the_key() {
    let cases: &[(&str, &str)] = &[
        (
            "resolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
            "yaml",
        ),
        (&format!("{YAML}frobnicate: 1\n"), "yaml"),
        (
            &YAML.replace("[-1.0, 2.0, 0.0]", "[-1.0, 2.0, 0.3]"),
            "origin[2]",
        ),
        (&YAML.replace("[-1.0, 2.0, 0.0]", "[-1.0, 2.0]"), "origin"),
        (
            &YAML.replace("free_thresh: 0.196", "free_thresh: 0.9"),
            "free_thresh",
        ),
        (
            &YAML.replace("occupied_thresh: 0.65", "occupied_thresh: 1.5"),
            "occupied_thresh",
        ),
        (
            &YAML.replace("resolution: 0.5", "resolution: 0"),
            "resolution",
        ),
        (&YAML.replace("negate: 0", "negate: 2"), "negate"),
        (&YAML.replace("image: m.pgm", "image: ''"), "image"),
        ("image: [", "yaml"),
    ];
    for (yaml, field) in cases {
        match MapMeta::parse(yaml) {
            Err(MapIoError::Meta { field: f, message }) => {
                assert_eq!(&f, field, "{yaml:?}: {message}");
                assert!(!message.is_empty());
            }
            other => panic!("{yaml:?}: {other:?}"),
        }
    }
    // negate as a boolean, and mode omitted, are map_server's too
    let m = meta(&YAML.replace("negate: 0", "negate: true"));
    assert!(m.negate);
}

#[test]
fn bad_images_are_refused_before_any_allocation_of_their_size() {
    let m = meta(YAML);
    assert!(matches!(
        m.decode(b"not an image", 100),
        Err(MapIoError::Image(_))
    ));
    // a header claiming 100000×100000 is refused by its dimensions
    let huge = b"P5\n100000 100000\n255\n".to_vec();
    let err = m.decode(&huge, 4_000_000).unwrap_err().to_string();
    assert!(err.contains("at most"), "{err}");
    // truncated pixel data
    let mut short = pgm(4, 4, &[0; 16]);
    short.truncate(short.len() - 5);
    assert!(matches!(m.decode(&short, 100), Err(MapIoError::Image(_))));
}

#[test]
fn listing_reads_the_summaries_and_decodes_nothing() {
    let dir = common::temp_dir("maps-summary");
    let a = MapStore::open(&dir, 1 << 20).unwrap();
    let (put, _) = a
        .put("hall", YAML, &pgm(3, 2, &[254, 0, 0, 205, 0, 254]))
        .unwrap();
    let b = MapStore::open(&dir, 1 << 20).unwrap();
    let want = b.get("hall").unwrap().1;
    // put keeps what it decoded: the same info another store decodes, served from memory
    assert_eq!(*put, *want);
    assert!(std::sync::Arc::ptr_eq(&put, &a.get("hall").unwrap().1));
    // a fresh store lists from the summary: the same info, though the image is unreadable now
    let image = dir.join(&want.meta.image);
    let c = MapStore::open(&dir, 1 << 20).unwrap();
    std::fs::write(&image, b"not an image").unwrap();
    let listed = c.list();
    assert_eq!(listed.len(), 1);
    assert_eq!(*listed[0], *want);
    // 254 is free, 0 occupied and 205 unknown in trinary mode
    assert_eq!(
        (
            listed[0].cells.free,
            listed[0].cells.occupied,
            listed[0].cells.unknown
        ),
        (2, 3, 1)
    );
    // without its summary (a store written before summaries) the map is decoded instead
    std::fs::remove_file(dir.join(format!("{}.json", want.meta.image))).unwrap();
    assert!(MapStore::open(&dir, 1 << 20).unwrap().list().is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The store's files, leaving out its lock file.
fn stored_files(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n != ".lock")
        .collect();
    v.sort();
    v
}

#[test]
fn two_stores_on_one_directory_see_each_others_writes() {
    let dir = common::temp_dir("maps-shared");
    // collecting at once, so the files left are exactly the ones some YAML names
    let a = MapStore::open(&dir, 1 << 20)
        .unwrap()
        .with_gc_grace(std::time::Duration::ZERO);
    let b = MapStore::open(&dir, 1 << 20).unwrap();
    assert!(b.get("lobby").is_err());
    let (info, replaced) = a.put("lobby", YAML, &pgm(2, 1, &[254, 0])).unwrap();
    assert!(!replaced);
    assert_eq!(
        (info.width, info.cells.free, info.cells.occupied),
        (2, 1, 1)
    );
    let (map, _) = b.get("lobby").unwrap();
    assert_eq!(map.data.as_deref(), Some(&[0i8, 100][..]));
    // a replacement by one is read by the other (its YAML changed on disk)
    let (_, replaced) = a.put("lobby", YAML, &pgm(3, 1, &[0, 0, 254])).unwrap();
    assert!(replaced);
    let (map, _) = b.get("lobby").unwrap();
    assert_eq!(map.data.as_deref(), Some(&[100i8, 100, 0][..]));
    // the old image is collected: one YAML, one image and its summary
    assert_eq!(stored_files(&dir).len(), 3, "{:?}", stored_files(&dir));
    assert_eq!(b.list().len(), 1);
    a.delete("lobby").unwrap();
    assert!(b.get("lobby").is_err());
    assert!(stored_files(&dir).is_empty(), "{:?}", stored_files(&dir));
    // names never leave the directory, and read back the same on every file system
    for bad in [
        "",
        "../x",
        ".hidden",
        "a/b",
        "a..b",
        &"x".repeat(65),
        "abc.",
        "nul",
        "CON.map",
        "com1",
        "Lpt9",
        "a b",
    ] {
        assert!(a.put(bad, YAML, &pgm(1, 1, &[0])).is_err(), "{bad:?}");
        assert!(b.get(bad).is_err(), "{bad:?}");
    }
    for good in ["a", "abc.d", "a-b_c.2", "console", "com10", &"x".repeat(64)] {
        assert!(a.put(good, YAML, &pgm(1, 1, &[0])).is_ok(), "{good:?}");
        assert!(b.get(good).is_ok(), "{good:?}");
    }
}

#[test]
fn a_replaced_image_outlives_the_grace_period_and_interrupted_writes_are_collected() {
    let dir = common::temp_dir("maps-gc");
    let a = MapStore::open(&dir, 1 << 20).unwrap();
    a.put("hall", YAML, &pgm(2, 1, &[254, 0])).unwrap();
    let first = a.info("hall").unwrap().meta.image.clone();
    a.put("hall", YAML, &pgm(2, 1, &[0, 254])).unwrap();
    // a reader that read the first YAML still finds its image within the grace period
    assert!(dir.join(&first).exists());
    // a temporary file a killed writer left behind
    std::fs::write(dir.join(".hall.yaml.tmp-1-2"), b"half").unwrap();
    let collecting = MapStore::open(&dir, 1 << 20)
        .unwrap()
        .with_gc_grace(std::time::Duration::ZERO);
    collecting.put("other", YAML, &pgm(1, 1, &[0])).unwrap();
    assert!(!dir.join(&first).exists(), "the unnamed image is collected");
    assert!(!dir.join(".hall.yaml.tmp-1-2").exists());
    // what YAMLs name stays
    assert_eq!(
        collecting.get("hall").unwrap().0.data.as_deref(),
        Some(&[100i8, 0][..])
    );
    assert!(collecting.get("other").is_ok());
}

#[test]
fn concurrent_writers_and_readers_of_one_name_on_two_stores_never_see_a_broken_map() {
    // two stores on one directory (two replicas), collecting at once so that a reader racing a
    // replacement meets a missing image as often as it can; 200 rounds of two PUTs of different
    // images and a DELETE, all at once, with readers on both stores throughout
    let dir = common::temp_dir("maps-race");
    let a = std::sync::Arc::new(
        MapStore::open(&dir, 1 << 20)
            .unwrap()
            .with_gc_grace(std::time::Duration::ZERO),
    );
    let b = std::sync::Arc::new(
        MapStore::open(&dir, 1 << 20)
            .unwrap()
            .with_gc_grace(std::time::Duration::ZERO),
    );
    let img_a = pgm(2, 1, &[254, 0]);
    let img_b = pgm(2, 1, &[0, 254]);
    let want_a = vec![0i8, 100];
    let want_b = vec![100i8, 0];
    let mut reads = 0;
    for round in 0..200 {
        let delete = round % 3 == 0;
        std::thread::scope(|s| {
            let w1 = s.spawn(|| a.put("m", YAML, &img_a).map(|_| ()));
            let w2 = s.spawn(|| b.put("m", YAML, &img_b).map(|_| ()));
            let d = s.spawn(|| {
                if delete {
                    let _ = a.delete("m");
                }
            });
            let mut readers = Vec::new();
            for store in [&a, &b] {
                readers.push(s.spawn(|| {
                    let mut n = 0;
                    for _ in 0..20 {
                        match store.get("m") {
                            Ok((m, _)) => {
                                let d = m.data.clone().unwrap();
                                assert!(d == want_a || d == want_b, "round {round}: {d:?}");
                                n += 1;
                            }
                            Err(hplsv::maps::MapStoreError::NotFound(_)) => {}
                            Err(e) => panic!("round {round}: a broken map: {e}"),
                        }
                    }
                    n
                }));
            }
            w1.join().unwrap().unwrap();
            w2.join().unwrap().unwrap();
            d.join().unwrap();
            for r in readers {
                reads += r.join().unwrap();
            }
        });
        // settled: both stores agree with each other and with the listing
        let (ga, gb) = (a.get("m"), b.get("m"));
        match (&ga, &gb) {
            (Ok((x, _)), Ok((y, _))) => {
                assert_eq!(x.data, y.data, "round {round}");
                assert_eq!(a.list().len(), 1, "round {round}");
                assert_eq!(b.list().len(), 1, "round {round}");
            }
            (Err(_), Err(_)) => assert!(a.list().is_empty() && b.list().is_empty()),
            _ => panic!("round {round}: the stores disagree"),
        }
    }
    assert!(reads > 0, "the readers read the map at least once");
}

// ---- HTTP ----

fn app(dir: &std::path::Path, token: Option<&str>) -> axum::Router {
    let reg = ModelRegistry::empty(Runtime::Unavailable("not needed".into()));
    let config = HttpConfig {
        maps_dir: Some(dir.to_path_buf()),
        admin_token: token.map(str::to_string),
        ..HttpConfig::default()
    };
    common::local_app(common::state_with(reg, Limits::default(), config))
}

/// A multipart body with the given parts (name, file name, bytes).
fn multipart(parts: &[(&str, &[u8])]) -> (String, Vec<u8>) {
    let boundary = "hplsv-test-boundary";
    let mut body = Vec::new();
    for (name, bytes) in parts {
        body.extend_from_slice(
            format!("--{boundary}\r\nContent-Disposition: form-data; name=\"{name}\"; filename=\"{name}\"\r\nContent-Type: application/octet-stream\r\n\r\n").as_bytes(),
        );
        body.extend_from_slice(bytes);
        body.extend_from_slice(b"\r\n");
    }
    body.extend_from_slice(format!("--{boundary}--\r\n").as_bytes());
    (format!("multipart/form-data; boundary={boundary}"), body)
}

async fn put(
    app: &axum::Router,
    name: &str,
    parts: &[(&str, &[u8])],
    bearer: Option<&str>,
) -> (StatusCode, Value) {
    use http_body_util::BodyExt;
    use tower::ServiceExt;
    let (ct, body) = multipart(parts);
    let mut req = axum::http::Request::put(format!("/v1/maps/{name}")).header("content-type", ct);
    if let Some(t) = bearer {
        req = req.header("authorization", format!("Bearer {t}"));
    }
    let res = app
        .clone()
        .oneshot(req.body(axum::body::Body::from(body)).unwrap())
        .await
        .unwrap();
    let status = res.status();
    let bytes = res.into_body().collect().await.unwrap().to_bytes();
    (
        status,
        serde_json::from_slice(&bytes).unwrap_or(Value::Null),
    )
}

/// Stores `room()` as the map `room` on a tokenless app, as most tests' first step.
async fn put_room(app: &axum::Router) {
    let (s, info) = put(
        app,
        "room",
        &[("yaml", YAML.as_bytes()), ("image", &room())],
        None,
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{info}");
}

async fn get(
    app: &axum::Router,
    method: &str,
    uri: &str,
    body: Option<&Value>,
) -> (StatusCode, Value) {
    let (s, _, b) = common::send(app, method, uri, body, None).await;
    (s, serde_json::from_slice(&b).unwrap_or(Value::Null))
}

/// A 12×12 room at 0.5 m: walls round the edge, a wall across the middle with a gap.
fn room() -> Vec<u8> {
    let (w, h) = (12, 12);
    let mut px = vec![254u8; w * h];
    for y in 0..h {
        for x in 0..w {
            if x == 0 || y == 0 || x == w - 1 || y == h - 1 || (x == 6 && y > 3) {
                px[y * w + x] = 0;
            }
        }
    }
    pgm(w, h, &px)
}

fn scene_on(map: Value) -> Value {
    json!({
        "map": map,
        "start": {"x": 0.25, "y": 3.25, "yaw": 0.0},
        "goal": {"x": 3.75, "y": 3.25},
        "planner": "astar",
    })
}

#[tokio::test]
async fn a_stored_map_plans_like_the_same_grid_sent_inline() {
    let dir = common::temp_dir("maps-http");
    let app = app(&dir, None);
    let (s, info) = put(
        &app,
        "room",
        &[("yaml", YAML.as_bytes()), ("image", &room())],
        None,
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{info}");
    assert_eq!(
        (info["width"].as_u64(), info["height"].as_u64()),
        (Some(12), Some(12))
    );
    assert_eq!(info["meta"]["origin"], json!([-1.0, 2.0, 0.0]));

    let (s, list) = get(&app, "GET", "/v1/maps", None).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(list["maps"].as_array().unwrap().len(), 1);
    let (s, grid) = get(&app, "GET", "/v1/maps/room/grid", None).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(grid["data"].as_array().unwrap().len(), 144);

    let (s, named) = get(
        &app,
        "POST",
        "/v1/plan",
        Some(&scene_on(json!({"name": "room"}))),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{named}");
    let (s, inline) = get(&app, "POST", "/v1/plan", Some(&scene_on(grid))).await;
    assert_eq!(s, StatusCode::OK, "{inline}");
    assert_eq!(named["found"], true);
    assert_eq!(named["path"], inline["path"]);
    // the wall across the middle is in the way: the path goes round through the gap
    assert!(
        named["length_m"].as_f64().unwrap() > 3.6,
        "{}",
        named["length_m"]
    );

    // a bad upload changes nothing: the map still plans the same
    let (s, p) = put(
        &app,
        "room",
        &[("yaml", YAML.as_bytes()), ("image", b"junk")],
        None,
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(p["field"], "image");
    let bad_yaml = YAML.replace("[-1.0, 2.0, 0.0]", "[-1.0, 2.0, 1.0]");
    let (s, p) = put(
        &app,
        "room",
        &[("yaml", bad_yaml.as_bytes()), ("image", &room())],
        None,
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(p["field"], "yaml.origin[2]");
    // a YAML that is not map_server's at all names the part (it was `yaml.yaml`)
    let (s, p) = put(
        &app,
        "room",
        &[("yaml", b"resolution: [unclosed"), ("image", &room())],
        None,
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{p}");
    assert_eq!(p["field"], "yaml", "{p}");
    let (s, p) = put(&app, "room", &[("yaml", YAML.as_bytes())], None).await;
    assert_eq!(
        (s, p["field"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("image"))
    );
    let (s, p) = put(
        &app,
        "room",
        &[
            ("yaml", YAML.as_bytes()),
            ("image", &room()),
            ("extra", b"x"),
        ],
        None,
    )
    .await;
    assert_eq!(
        (s, p["field"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("extra"))
    );
    let (s, again) = get(
        &app,
        "POST",
        "/v1/plan",
        Some(&scene_on(json!({"name": "room"}))),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(again["path"], named["path"]);

    // a replacement is a 200
    let (s, _) = put(
        &app,
        "room",
        &[("yaml", YAML.as_bytes()), ("image", &room())],
        None,
    )
    .await;
    assert_eq!(s, StatusCode::OK);

    // unknown and invalid names; a map that is both a name and a grid
    let (s, p) = get(
        &app,
        "POST",
        "/v1/plan",
        Some(&scene_on(json!({"name": "nope"}))),
    )
    .await;
    assert_eq!(s, StatusCode::NOT_FOUND, "{p}");
    let (s, p) = get(
        &app,
        "POST",
        "/v1/plan",
        Some(&scene_on(json!({"name": "../etc"}))),
    )
    .await;
    assert_eq!(
        (s, p["field"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("map.name"))
    );
    let (s, _) = get(
        &app,
        "POST",
        "/v1/plan",
        Some(&scene_on(json!({"name": "room", "width": 3}))),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    let (s, _) = get(&app, "GET", "/v1/maps/nope", None).await;
    assert_eq!(s, StatusCode::NOT_FOUND);

    // not multipart: 415
    let (s, _, _) = common::send(&app, "PUT", "/v1/maps/room", Some(&json!({})), None).await;
    assert_eq!(s, StatusCode::UNSUPPORTED_MEDIA_TYPE);

    let (s, _) = get(&app, "DELETE", "/v1/maps/room", None).await;
    assert_eq!(s, StatusCode::NO_CONTENT);
    let (s, _) = get(
        &app,
        "POST",
        "/v1/plan",
        Some(&scene_on(json!({"name": "room"}))),
    )
    .await;
    assert_eq!(s, StatusCode::NOT_FOUND);
}

#[tokio::test]
async fn map_writes_are_authorised() {
    let dir = common::temp_dir("maps-auth");
    let token = "a-long-random-admin-token";
    let app = app(&dir, Some(token));
    let parts: &[(&str, &[u8])] = &[("yaml", YAML.as_bytes()), ("image", &room())];
    let (s, _) = put(&app, "room", parts, None).await;
    assert_eq!(s, StatusCode::UNAUTHORIZED);
    let (s, _) = put(&app, "room", parts, Some("wrong-token-wrong-token")).await;
    assert_eq!(s, StatusCode::UNAUTHORIZED);
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
    let (s, _) = put(&app, "room", parts, Some(token)).await;
    assert_eq!(s, StatusCode::CREATED);
    let (s, _) = get(&app, "DELETE", "/v1/maps/room", None).await;
    assert_eq!(s, StatusCode::UNAUTHORIZED);
}

#[tokio::test]
async fn nav_msgs_output_is_what_a_ros_node_publishes() {
    let dir = common::temp_dir("maps-nav");
    let app = app(&dir, None);
    put_room(&app).await;
    let mut req = scene_on(json!({"name": "room"}));
    req["start"] = json!({"x": 0.1, "y": 3.3, "yaw": 0.3});
    req["goal"] = json!({"x": 3.7, "y": 3.2, "yaw": 1.0});
    req["output"] = json!("nav_msgs");
    req["include_cost_map"] = json!(true);
    req["ros"] = json!({"frame_id": "world", "stamp": {"sec": 12, "nanosec": 34}});
    let (s, r) = get(&app, "POST", "/v1/plan", Some(&req)).await;
    assert_eq!(s, StatusCode::OK, "{r}");
    let path = &r["nav_msgs"]["path"];
    assert_eq!(
        path["header"],
        json!({"stamp": {"sec": 12, "nanosec": 34}, "frame_id": "world"})
    );
    let poses = path["poses"].as_array().unwrap();
    assert!(poses.len() >= 3);
    let yaw = |p: &Value| {
        let q = &p["pose"]["orientation"];
        assert_eq!((q["x"].as_f64(), q["y"].as_f64()), (Some(0.0), Some(0.0)));
        let (z, w) = (q["z"].as_f64().unwrap(), q["w"].as_f64().unwrap());
        assert!((z * z + w * w - 1.0).abs() < 1e-12);
        2.0 * z.atan2(w)
    };
    // first pose: the start pose itself; last: the goal, in its yaw
    let first = &poses[0]["pose"]["position"];
    assert_eq!(
        (first["x"].as_f64(), first["y"].as_f64()),
        (Some(0.1), Some(3.3))
    );
    assert!((yaw(&poses[0]) - 0.3).abs() < 1e-12);
    let last = poses.last().unwrap();
    assert_eq!(
        (
            last["pose"]["position"]["x"].as_f64(),
            last["pose"]["position"]["y"].as_f64()
        ),
        (Some(3.7), Some(3.2))
    );
    assert!((yaw(last) - 1.0).abs() < 1e-12);
    // without turns in place, no two consecutive inner poses share a position
    for w in poses[1..poses.len() - 1].windows(2) {
        assert_ne!(w[0]["pose"]["position"], w[1]["pose"]["position"]);
    }
    for p in poses {
        assert_eq!(p["header"], path["header"]);
    }
    // with them, one pose per lattice state, the first and last replaced by start and goal
    req["ros"]["turns_in_place"] = json!(true);
    let (_, r2) = get(&app, "POST", "/v1/plan", Some(&req)).await;
    let n = r2["nav_msgs"]["path"]["poses"].as_array().unwrap().len();
    assert_eq!(n, r2["path"].as_array().unwrap().len());
    assert!(n >= poses.len());

    // the grid, as nav_msgs/OccupancyGrid: walls 100, the inflation beside them 1..=99,
    // everything else free (astar prices nothing social)
    let grid = &r["nav_msgs"]["occupancy_grid"];
    assert_eq!(grid["info"]["width"], 12);
    assert_eq!(grid["info"]["resolution"], 0.5);
    assert_eq!(
        grid["info"]["origin"]["position"],
        json!({"x": -1.0, "y": 2.0, "z": 0.0})
    );
    let data: Vec<i64> = grid["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_i64().unwrap())
        .collect();
    assert_eq!(data.len(), 144);
    assert!(data.iter().all(|v| (-1..=100).contains(v)), "int8 −1..=100");
    assert_eq!(data[0], 100, "a corner is wall");
    assert_eq!(data.iter().filter(|&&v| v == 100).count(), 44 + 7);
    assert!(
        r["nav_msgs"].get("costmap").is_none(),
        "nav2_msgs/Costmap only on request"
    );
    // on request, the nav2_msgs/Costmap: the same cells in Nav2 values, which the grid
    // translates as Nav2's publisher does
    req["ros"]["costmap"] = json!(true);
    let (_, r3) = get(&app, "POST", "/v1/plan", Some(&req)).await;
    let cm = &r3["nav_msgs"]["costmap"];
    assert_eq!(
        (
            cm["metadata"]["size_x"].as_u64(),
            cm["metadata"]["size_y"].as_u64()
        ),
        (Some(12), Some(12))
    );
    assert_eq!(cm["metadata"]["layer"], "hplsv");
    let costs: Vec<u8> = cm["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as u8)
        .collect();
    let og: Vec<i64> = r3["nav_msgs"]["occupancy_grid"]["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_i64().unwrap())
        .collect();
    assert!(
        costs
            .iter()
            .zip(&og)
            .all(|(&c, &o)| hplsv::planner::ros::occupancy_of(c) as i64 == o)
    );
    assert_eq!(costs.iter().filter(|&&c| c == 254).count(), 44 + 7);
    assert!(
        costs.iter().any(|&c| (1..=252).contains(&c)),
        "inflation beside the walls"
    );
    // the float map now says where it is
    assert_eq!(r["cost_map"]["resolution"], 0.5);
    assert_eq!(r["cost_map"]["origin"], json!({"x": -1.0, "y": 2.0}));

    // bad frame ids are refused by field
    req["ros"] = json!({"frame_id": "has space"});
    let (s, p) = get(&app, "POST", "/v1/plan", Some(&req)).await;
    assert_eq!(
        (s, p["field"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("ros.frame_id"))
    );
    // unknown fields, and the array a derived struct would take, are refused
    for bad in [
        json!({"frame": "map"}),
        json!([null]),
        json!(null),
        json!(["map", null, true]),
    ] {
        req["ros"] = bad.clone();
        let (s, _) = get(&app, "POST", "/v1/plan", Some(&req)).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{bad}");
    }
}

#[tokio::test]
async fn social_costs_stay_below_lethal_and_unknown_is_255() {
    let dir = common::temp_dir("maps-social");
    let app = app(&dir, None);
    let mut req = common::demo_json();
    req["planner"] = json!("oracle");
    req["output"] = json!("nav_msgs");
    req["include_cost_map"] = json!(true);
    req["ros"] = json!({"costmap": true});
    // the demo at its own scale (1 m cells): a point robot, so nothing is inscribed
    req["params"] = common::point_robot();
    // an unknown cell in the corner, away from everything
    let (w, h) = (
        req["map"]["width"].as_u64().unwrap() as usize,
        req["map"]["height"].as_u64().unwrap() as usize,
    );
    let mut data = vec![0i64; w * h];
    data[w * h - 1] = -1;
    req["map"]["data"] = json!(data);
    let (s, r) = get(&app, "POST", "/v1/plan", Some(&req)).await;
    assert_eq!(s, StatusCode::OK, "{r}");
    let grid: Vec<u64> = r["nav_msgs"]["costmap"]["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    let floats: Vec<f64> = r["cost_map"]["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(grid[w * h - 1], 255);
    let social = grid.iter().filter(|&&v| (1..=252).contains(&v)).count();
    assert!(social > 0, "the oracle's queue zone is priced");
    assert!(
        grid.iter().all(|&v| v <= 252 || v >= 254),
        "253 is never used"
    );
    for (k, (&g, &c)) in grid.iter().zip(&floats).enumerate() {
        if g <= 252 {
            assert_eq!(g, (c * 252.0).round() as u64, "cell {k}");
        }
    }
    // people are lethal
    assert!(grid.iter().filter(|&&v| v == 254).count() >= req["people"].as_array().unwrap().len());
}

#[test]
fn origin_may_be_map_servers_array() {
    let mut v = common::demo_json();
    v["map"]["origin"] = json!([-2.0, -1.0, 0.0]);
    let req: hplsv::planner::PlanRequest = serde_json::from_value(v.clone()).unwrap();
    assert_eq!(
        (req.scene.map.origin.x, req.scene.map.origin.y),
        (-2.0, -1.0)
    );
    v["map"]["origin"] = json!([-2.0, -1.0]);
    assert!(serde_json::from_value::<hplsv::planner::PlanRequest>(v.clone()).is_ok());
    for bad in [
        json!([1.0]),
        json!([1.0, 2.0, 0.0, 4.0]),
        json!({"x": 1.0, "y": 2.0, "z": 0.0}),
    ] {
        v["map"]["origin"] = bad.clone();
        assert!(
            serde_json::from_value::<hplsv::planner::PlanRequest>(v.clone()).is_err(),
            "{bad}"
        );
    }
}

#[test]
fn cli_plans_on_a_map_server_map() {
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_hplsv"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, out, err) = run(&[
        "plan",
        "--map",
        "examples/maps/room.yaml",
        "examples/maps/room-scene.json",
        "--planner",
        "oracle",
        "--nav-msgs",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let r: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(r["found"], true);
    assert_eq!(r["violations"], 0);
    assert_eq!(r["nav_msgs"]["path"]["header"]["frame_id"], "map");
    let (code, _, err) = run(&[
        "plan",
        "--map",
        "examples/maps/room.yaml",
        "examples/demo-30x30.json",
    ]);
    assert_eq!(code, Some(2));
    assert!(err.contains("map of its own"), "{err}");
    assert_eq!(err.trim().lines().count(), 1);
    let (code, _, err) = run(&[
        "plan",
        "--map",
        "examples/maps/nope.yaml",
        "examples/maps/room-scene.json",
    ]);
    assert_eq!(code, Some(2));
    assert!(err.contains("cannot read"), "{err}");
}

#[tokio::test]
async fn a_map_upload_is_bounded_in_size_and_in_time() {
    use futures_util::StreamExt;
    use tower::ServiceExt;
    let dir = common::temp_dir("maps-bounds");
    let reg = ModelRegistry::empty(Runtime::Unavailable("not needed".into()));
    let config = HttpConfig {
        maps_dir: Some(dir.clone()),
        max_body_bytes: 4096,
        body_timeout: std::time::Duration::from_millis(200),
        ..HttpConfig::default()
    };
    let app = common::local_app(common::state_with(reg, Limits::default(), config));
    // over the body limit: a 413, as for any other body
    let big = pgm(100, 100, &[254; 10_000]);
    let (s, p) = put(
        &app,
        "big",
        &[("yaml", YAML.as_bytes()), ("image", &big)],
        None,
    )
    .await;
    assert_eq!(s, StatusCode::PAYLOAD_TOO_LARGE, "{p}");
    assert_eq!(p["type"], "urn:hplsv:problem:too-large", "{p}");
    // a body that stops arriving: a 408 at the body timeout, not an open connection
    let (ct, body) = multipart(&[("yaml", YAML.as_bytes())]);
    let head = body[..40].to_vec();
    let stalled =
        futures_util::stream::once(
            async move { Ok::<_, std::io::Error>(bytes::Bytes::from(head)) },
        )
        .chain(futures_util::stream::pending());
    let req = axum::http::Request::put("/v1/maps/slow")
        .header("content-type", ct)
        .body(axum::body::Body::from_stream(stalled))
        .unwrap();
    let res = tokio::time::timeout(std::time::Duration::from_secs(20), app.clone().oneshot(req))
        .await
        .expect("answered at the body timeout")
        .unwrap();
    assert_eq!(res.status(), StatusCode::REQUEST_TIMEOUT);
    // neither changed anything
    assert_eq!(
        get(&app, "GET", "/v1/maps", None).await.1["maps"],
        json!([])
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn two_servers_racing_on_one_map_never_break_it() {
    // two servers on one maps directory (with the store's default grace period), and in each
    // of 200 rounds a PUT on each of two images, a DELETE on every third, and plans and grid
    // reads on both, all at once: no 500, no plan on a third map, and afterwards both servers
    // agree with each other
    let dir = common::temp_dir("maps-race-http");
    let (one, two) = (app(&dir, None), app(&dir, None));
    let a = room();
    let mut b_px = vec![254u8; 144];
    b_px[0] = 0;
    let b = pgm(12, 12, &b_px);
    let mut broken = 0;
    for round in 0..200 {
        let reads = |app: axum::Router| async move {
            let mut codes = Vec::new();
            for _ in 0..3 {
                codes.push(get(&app, "GET", "/v1/maps/m/grid", None).await.0);
                let (s, _) = get(
                    &app,
                    "POST",
                    "/v1/plan",
                    Some(&scene_on(json!({"name": "m"}))),
                )
                .await;
                codes.push(s);
            }
            codes
        };
        let (parts_a, parts_b) = (
            [("yaml", YAML.as_bytes()), ("image", &a[..])],
            [("yaml", YAML.as_bytes()), ("image", &b[..])],
        );
        let (p1, p2, d, r1, r2) = tokio::join!(
            put(&one, "m", &parts_a, None),
            put(&two, "m", &parts_b, None),
            async {
                if round % 3 == 0 {
                    get(&one, "DELETE", "/v1/maps/m", None).await.0
                } else {
                    StatusCode::NO_CONTENT
                }
            },
            reads(one.clone()),
            reads(two.clone()),
        );
        let ok_put = |s: StatusCode| s == StatusCode::OK || s == StatusCode::CREATED;
        let ok_read = |s: &StatusCode| *s == StatusCode::OK || *s == StatusCode::NOT_FOUND;
        let settled = (
            get(&one, "GET", "/v1/maps/m/grid", None).await,
            get(&two, "GET", "/v1/maps/m/grid", None).await,
        );
        let listed = (
            get(&one, "GET", "/v1/maps", None).await.1["maps"]
                .as_array()
                .unwrap()
                .len(),
            get(&two, "GET", "/v1/maps", None).await.1["maps"]
                .as_array()
                .unwrap()
                .len(),
        );
        let agree = settled.0 == settled.1
            && (settled.0.0 == StatusCode::OK) == (listed == (1, 1))
            && (settled.0.0 == StatusCode::NOT_FOUND) == (listed == (0, 0));
        if !(ok_put(p1.0)
            && ok_put(p2.0)
            && (d == StatusCode::NO_CONTENT || d == StatusCode::NOT_FOUND)
            && r1.iter().chain(&r2).all(ok_read)
            && agree)
        {
            broken += 1;
            eprintln!(
                "round {round}: puts {} {}, delete {d}, reads {r1:?} {r2:?}, settled {} {}, listed {listed:?}",
                p1.0, p2.0, settled.0.0, settled.1.0
            );
        }
    }
    assert_eq!(broken, 0, "broken rounds of 200");
}

#[tokio::test]
async fn a_batch_on_a_stored_map_plans_each_planner_on_it() {
    let dir = common::temp_dir("maps-batch");
    let app = app(&dir, None);
    put_room(&app).await;
    let mut body = scene_on(json!({"name": "room"}));
    body.as_object_mut().unwrap().remove("planner");
    body["plans"] = json!([{"planner": "astar"}, {"planner": "oracle"}]);
    let (s, v) = get(&app, "POST", "/v1/plan/batch", Some(&body)).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let (s, alone) = get(
        &app,
        "POST",
        "/v1/plan",
        Some(&scene_on(json!({"name": "room"}))),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(v["plans"][0]["plan"]["path"], alone["path"]);
    assert_eq!(v["plans"][1]["plan"]["found"], true);
    body["map"] = json!({"name": "nope"});
    let (s, p) = get(&app, "POST", "/v1/plan/batch", Some(&body)).await;
    assert_eq!(s, StatusCode::NOT_FOUND, "{p}");
    assert!(p["detail"].as_str().unwrap().contains("\"nope\""), "{p}");
}

/// A PNG's size and grey pixels, top row first.
fn grey_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let img = image::load_from_memory_with_format(bytes, image::ImageFormat::Png)
        .unwrap()
        .to_luma8();
    (img.width(), img.height(), img.into_raw())
}

#[test]
fn a_thumbnail_keeps_thin_walls_the_map_s_orientation_and_map_saver_s_shades() {
    // 40×20 cells, free, a one-cell wall at x = 13, an unknown block bottom-left (rows 0–3)
    let (w, h) = (40usize, 20usize);
    let mut data = vec![0i8; w * h];
    for y in 0..h {
        data[y * w + 13] = 100;
    }
    for y in 0..4 {
        for x in 0..8 {
            data[y * w + x] = -1;
        }
    }
    let map = hplsv::scene::MapSpec {
        width: w as u32,
        height: h as u32,
        resolution: 0.05,
        origin: hplsv::scene::Origin {
            x: 0.0,
            y: 0.0,
            yaw: None,
        },
        data: Some(data),
    };
    // (asked side, expected size)
    let cases = [(16, (16, 8)), (20, (20, 10)), (256, (40, 20))];
    for (side, want) in cases {
        let (tw, th, px) = grey_png(&hplsv::mapio::thumbnail(&map, side));
        assert_eq!((tw, th), want, "side {side}");
        let (tw, th) = (tw as usize, th as usize);
        let at = |x: usize, y_map: usize| px[(th - 1 - y_map * th / h) * tw + x * tw / w];
        // the wall survives every downscale: its pixel is black on every row
        for y in 0..h {
            assert_eq!(at(13, y), 0, "side {side}: wall at row {y}");
        }
        // map_saver's shades, and the map's first rows at the picture's bottom
        assert_eq!(at(0, 0), 205, "side {side}: unknown bottom-left");
        assert_eq!(at(0, h - 1), 254, "side {side}: free top-left");
        assert_eq!(at(30, 10), 254, "side {side}: free");
    }
    // sides outside the bound are clamped to it
    let (tw, _, _) = grey_png(&hplsv::mapio::thumbnail(&map, 1));
    assert_eq!(tw, 16, "16 px at least");
}

#[tokio::test]
async fn a_stored_map_s_thumbnail_is_a_png_revalidated_by_its_etag() {
    use http_body_util::BodyExt;
    use tower::ServiceExt;
    let dir = common::temp_dir("maps-thumb");
    let app = app(&dir, None);
    put_room(&app).await;
    let fetch = |uri: &str, etag: Option<&str>| {
        let mut req = axum::http::Request::get(uri);
        if let Some(t) = etag {
            req = req.header("if-none-match", t);
        }
        let app = app.clone();
        let req = req.body(axum::body::Body::empty()).unwrap();
        async move {
            let res = app.oneshot(req).await.unwrap();
            let status = res.status();
            let h = res.headers().clone();
            let b = res.into_body().collect().await.unwrap().to_bytes().to_vec();
            (status, h, b)
        }
    };
    let (s, h, png) = fetch("/v1/maps/room/thumbnail?size=16", None).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(h["content-type"], "image/png");
    assert_eq!(h["cache-control"], "no-cache");
    let (tw, th, px) = grey_png(&png);
    assert_eq!((tw, th), (12, 12), "a 12×12 map keeps its size");
    // the room's picture is its image: walls black round the edge, free inside
    assert_eq!((px[0], px[5 * 12 + 3]), (0, 254));
    let etag = h["etag"].to_str().unwrap().to_string();
    let (s, h, body) = fetch("/v1/maps/room/thumbnail?size=16", Some(&etag)).await;
    assert_eq!((s, body.len()), (StatusCode::NOT_MODIFIED, 0));
    assert_eq!(h["etag"].to_str().unwrap(), etag);
    // a replaced map is a new picture under the same URL
    let (s, _) = put(
        &app,
        "room",
        &[
            ("yaml", YAML.replace("negate: 0", "negate: 1").as_bytes()),
            ("image", &room()),
        ],
        None,
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    let (s, h, png) = fetch("/v1/maps/room/thumbnail?size=16", Some(&etag)).await;
    assert_eq!(s, StatusCode::OK);
    assert_ne!(h["etag"].to_str().unwrap(), etag);
    assert_eq!(grey_png(&png).2[0], 254, "negated: the walls read as free");
    // bad queries and names
    for (uri, status) in [
        (
            "/v1/maps/room/thumbnail?size=15",
            StatusCode::UNPROCESSABLE_ENTITY,
        ),
        (
            "/v1/maps/room/thumbnail?size=257",
            StatusCode::UNPROCESSABLE_ENTITY,
        ),
        (
            "/v1/maps/room/thumbnail?size=big",
            StatusCode::UNPROCESSABLE_ENTITY,
        ),
        (
            "/v1/maps/room/thumbnail?bogus=1",
            StatusCode::UNPROCESSABLE_ENTITY,
        ),
        ("/v1/maps/nope/thumbnail", StatusCode::NOT_FOUND),
        ("/v1/maps/abc./thumbnail", StatusCode::UNPROCESSABLE_ENTITY),
    ] {
        let (s, h, b) = fetch(uri, None).await;
        assert_eq!(s, status, "{uri}: {}", String::from_utf8_lossy(&b));
        assert_eq!(h["content-type"], "application/problem+json", "{uri}");
    }
}

/// A building's floor, 4000 × 4000 cells at 0.05 m (200 m square; the seeded office of
/// `hplsv::floorplan`), is stored (it was a 422 at 4,194,304 cells) and planned on by name;
/// the second plan, to another goal, reuses the map's static layer instead of inflating the
/// 16 million cells again.
#[tokio::test]
async fn a_building_sized_map_is_stored_and_its_static_layer_shared_by_its_plans() {
    let dir = common::temp_dir("maps-floor");
    let reg = ModelRegistry::empty(Runtime::Unavailable("not needed".into()));
    let state = common::state_with(
        reg,
        Limits::default(),
        HttpConfig {
            maps_dir: Some(dir.clone()),
            ..HttpConfig::default()
        },
    );
    let planner = state.planner.clone();
    let app = common::local_app(state);
    let side = 4000;
    let floor = hplsv::floorplan::office(5, side, side, 0.05);
    // map_saver's trinary image: occupied black, free white, rows top first
    let d = floor.data.as_ref().unwrap();
    let mut px = vec![254u8; side * side];
    for y in 0..side {
        for x in 0..side {
            if d[(side - 1 - y) * side + x] >= 65 {
                px[y * side + x] = 0;
            }
        }
    }
    let yaml = "image: floor.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n";
    let (s, info) = put(
        &app,
        "floor",
        &[("yaml", yaml.as_bytes()), ("image", &pgm(side, side, &px))],
        None,
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{info}");
    assert_eq!(info["width"], side, "{info}");
    // free cells for the default robot, far apart: corridors of the floor
    let free = |x: f64, y: f64| {
        let (i, j) = ((x / 0.05) as usize, (y / 0.05) as usize);
        (i.saturating_sub(8)..i + 8)
            .all(|a| (j.saturating_sub(8)..j + 8).all(|b| d[b * side + a] == 0))
    };
    let mut ends = Vec::new();
    'find: for y in (20..190).step_by(3) {
        for x in (20..190).step_by(3) {
            if free(x as f64 + 0.5, y as f64 + 0.5) {
                ends.push((x as f64 + 0.5, y as f64 + 0.5));
                if ends.len() == 40 {
                    break 'find;
                }
            }
        }
    }
    assert!(ends.len() >= 3, "free cells on the floor: {ends:?}");
    let start = ends[0];
    let mut found = 0;
    for goal in [ends[ends.len() / 2], ends[ends.len() - 1]] {
        let body = json!({
            "map": {"name": "floor"},
            "start": {"x": start.0, "y": start.1, "yaw": 0.0},
            "goal": {"x": goal.0, "y": goal.1},
            "planner": "astar",
        });
        let (s, v) = get(&app, "POST", "/v1/plan", Some(&body)).await;
        assert_eq!(s, StatusCode::OK, "{v}");
        found += (v["found"] == true) as usize;
        assert!(v["lower_bound"].as_f64().unwrap() <= v["cost"].as_f64().unwrap());
    }
    assert_eq!(found, 2);
    let nav = planner.nav_stats();
    assert_eq!(nav.layer_builds, 1, "{nav:?}");
    assert!(nav.layer_hits >= 1, "{nav:?}");
    assert!(nav.layer_bytes >= side * side, "{nav:?}");
}
