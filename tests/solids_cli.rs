//! `densest shape` and `densest overlap` for solids (3D shape files), and
//! the other commands' refusal of them, against closed forms written out
//! here independently of crates/solids.

use crate::util::{densest, root};
use serde_json::Value;
use std::f64::consts::PI;

fn json(args: &[&str]) -> Value {
    let out = densest(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// What a solid's `shape --json` must say: volume, surface area (None: no
/// closed form yet), circumradius, inradius, central symmetry, and for
/// polyhedra the numbers of vertices and faces.
struct Expected {
    volume: f64,
    surface_area: Option<f64>,
    circumradius: f64,
    inradius: f64,
    centrally_symmetric: bool,
    vertices_faces: Option<(usize, usize)>,
}

/// A polyhedron at unit circumradius from its properties at edge `edge`
/// (volume and area per edge³, edge²) and its radii at that edge.
fn scaled(edge: f64, volume: f64, area: f64, circumradius: f64, inradius: f64) -> (f64, f64, f64) {
    let s = 1.0 / circumradius;
    (volume * (s * edge).powi(3), area * (s * edge).powi(2), inradius * s)
}

fn polyhedron(v: (f64, f64, f64), symmetric: bool, vertices: usize, faces: usize) -> Expected {
    Expected {
        volume: v.0,
        surface_area: Some(v.1),
        circumradius: 1.0,
        inradius: v.2,
        centrally_symmetric: symmetric,
        vertices_faces: Some((vertices, faces)),
    }
}

/// The closed forms of every 3D file in shapes/, by file name.
fn expected(file: &str) -> Expected {
    let s3 = 3f64.sqrt();
    let s5 = 5f64.sqrt();
    let phi = (1.0 + s5) / 2.0;
    // Each row: edge length at circumradius R, V/edge³, S/edge², R, inradius (all at that edge).
    let tetrahedron = scaled(1.0, 1.0 / (6.0 * 2f64.sqrt()), s3, 6f64.sqrt() / 4.0, 6f64.sqrt() / 12.0);
    let truncated_tetrahedron =
        scaled(2.0 * 2f64.sqrt(), 23.0 * 2f64.sqrt() / 12.0, 7.0 * s3, 11f64.sqrt(), s3);
    match file {
        "tetrahedron.toml" => polyhedron(tetrahedron, false, 4, 4),
        "cube.toml" => polyhedron(scaled(1.0, 1.0, 6.0, s3 / 2.0, 0.5), true, 8, 6),
        "octahedron.toml" => polyhedron(
            scaled(1.0, 2f64.sqrt() / 3.0, 2.0 * s3, 1.0 / 2f64.sqrt(), 1.0 / 6f64.sqrt()),
            true,
            6,
            8,
        ),
        "dodecahedron.toml" => polyhedron(
            scaled(
                1.0,
                (15.0 + 7.0 * s5) / 4.0,
                3.0 * (25.0 + 10.0 * s5).sqrt(),
                s3 * phi / 2.0,
                (250.0 + 110.0 * s5).sqrt() / 20.0,
            ),
            true,
            20,
            12,
        ),
        "icosahedron.toml" => polyhedron(
            scaled(
                1.0,
                5.0 * (3.0 + s5) / 12.0,
                5.0 * s3,
                (10.0 + 2.0 * s5).sqrt() / 4.0,
                phi * phi / (2.0 * s3),
            ),
            true,
            12,
            20,
        ),
        "cuboctahedron.toml" => polyhedron(
            scaled(1.0, 5.0 * 2f64.sqrt() / 3.0, 6.0 + 2.0 * s3, 1.0, 1.0 / 2f64.sqrt()),
            true,
            12,
            14,
        ),
        // perms (0, ±1, ±2): edge √2, R = √5, hexagons at distance √3.
        "truncated_octahedron.toml" => {
            polyhedron(scaled(2f64.sqrt(), 8.0 * 2f64.sqrt(), 6.0 + 12.0 * s3, 5f64.sqrt(), s3), true, 24, 14)
        }
        // perms (±3, ±1, ±1), an even count of minus signs: edge 2√2, R = √11, hexagons at √3.
        "archimedean_truncated_tetrahedron.toml" | "truncated_tetrahedron.toml" => {
            polyhedron(truncated_tetrahedron, false, 12, 8)
        }
        "snub_cube.toml" => {
            // Edge 1: V ≈ 7.889477399983 (tabulated), S = 6 + 8√3 (6 squares, 32 triangles),
            // R = √((3 − t)/(4(2 − t))), t the tribonacci constant.
            let t = (1.0 + (19.0 + 3.0 * 33f64.sqrt()).cbrt() + (19.0 - 3.0 * 33f64.sqrt()).cbrt()) / 3.0;
            let r = ((3.0 - t) / (4.0 * (2.0 - t))).sqrt();
            let (v, a, _) = scaled(1.0, 7.889477399983, 6.0 + 8.0 * s3, r, 0.0);
            Expected {
                volume: v,
                surface_area: Some(a),
                circumradius: 1.0,
                inradius: f64::NAN,
                centrally_symmetric: false,
                vertices_faces: Some((24, 38)),
            }
        }
        // Cube corners and octahedron tips at 2: 12 rhombi of diagonals 2√2 and 2.
        "rhombic_dodecahedron.toml" => Expected {
            volume: 16.0,
            surface_area: Some(24.0 * 2f64.sqrt()),
            circumradius: 2.0,
            inradius: 2f64.sqrt(),
            centrally_symmetric: true,
            vertices_faces: Some((14, 12)),
        },
        "sphere.toml" => round(4.0 / 3.0 * PI, Some(4.0 * PI), 1.0, 1.0),
        // Radius 1, cylinder length 2·aspect = 4.
        "spherocylinder.toml" => round(PI * (4.0 / 3.0 + 4.0), Some(4.0 * PI + 2.0 * PI * 4.0), 3.0, 1.0),
        // Prolate spheroid a = b = 1, c = √3: S = 2π(1 + (c/e)·asin e), e = √(1 − 1/c²).
        "ellipsoid.toml" => {
            let e = (2.0f64 / 3.0).sqrt();
            round(4.0 / 3.0 * PI * s3, Some(2.0 * PI * (1.0 + s3 / e * e.asin())), s3, 1.0)
        }
        // 8 Γ(1 + 1/2p)³ / Γ(1 + 3/2p) = 8 Γ(4/3)³ / Γ(2); corners at 3^(1/2 − 1/2p).
        "superball.toml" => {
            let gamma_4_3: f64 = 0.892_979_511_569_249_2;
            round(8.0 * gamma_4_3.powi(3), None, 3f64.powf(1.0 / 6.0), 1.0)
        }
        other => panic!("shapes/{other}: a 3D shape file without closed forms in this test"),
    }
}

fn round(volume: f64, surface_area: Option<f64>, circumradius: f64, inradius: f64) -> Expected {
    Expected { volume, surface_area, circumradius, inradius, centrally_symmetric: true, vertices_faces: None }
}

fn close(found: f64, want: f64, tol: f64, what: &str) {
    assert!((found - want).abs() <= tol * want.abs().max(1.0), "{what}: {found} vs {want}");
}

#[test]
fn every_3d_shape_file_reports_its_closed_forms() {
    let mut checked = 0;
    let mut paths: Vec<_> =
        std::fs::read_dir(root().join("shapes")).unwrap().map(|e| e.unwrap().path()).collect();
    paths.sort();
    for path in paths {
        let file = path.file_name().unwrap().to_str().unwrap().to_string();
        let rel = format!("shapes/{file}");
        let v = json(&["shape", &rel, "--json"]);
        if v["dim"] != 3 {
            assert!(v["area"].is_f64(), "{rel}: neither a 2D nor a 3D report");
            continue;
        }
        let want = expected(&file);
        // The snub cube's tabulated volume has 13 digits.
        let tol = if file == "snub_cube.toml" { 1e-11 } else { 1e-13 };
        close(v["volume"].as_f64().unwrap(), want.volume, tol, &format!("{rel} volume"));
        match want.surface_area {
            Some(a) => close(v["surface_area"].as_f64().unwrap(), a, 1e-13, &format!("{rel} area")),
            None => assert!(v["surface_area"].is_null(), "{rel}: {}", v["surface_area"]),
        }
        close(v["circumradius"].as_f64().unwrap(), want.circumradius, 1e-13, &format!("{rel} R"));
        if !want.inradius.is_nan() {
            close(v["inradius"].as_f64().unwrap(), want.inradius, 1e-13, &format!("{rel} r"));
        }
        assert_eq!(v["convex"], true, "{rel}");
        assert_eq!(v["centrally_symmetric"], want.centrally_symmetric, "{rel}");
        match want.vertices_faces {
            Some((nv, nf)) => {
                let vertices = v["vertices"].as_array().unwrap();
                let faces = v["faces"].as_array().unwrap();
                assert_eq!((vertices.len(), faces.len()), (nv, nf), "{rel}");
                assert!(vertices.iter().all(|p| p.as_array().unwrap().len() == 3), "{rel}");
                // Euler: V − E + F = 2, E = half the sum of the face sizes.
                let sizes: usize = faces.iter().map(|f| f.as_array().unwrap().len()).sum();
                assert_eq!(nv + nf, sizes / 2 + 2, "{rel}: Euler");
                let index_ok = |i: &Value| i.as_u64().is_some_and(|i| (i as usize) < nv);
                assert!(faces.iter().all(|f| f.as_array().unwrap().iter().all(index_ok)), "{rel}");
            }
            None => assert!(v.get("vertices").is_none() && v.get("faces").is_none(), "{rel}"),
        }
        checked += 1;
    }
    assert!(checked >= 15, "{checked} 3D shape files");
}

#[test]
fn set_overrides_a_solid_parameter() {
    // p = 1 is the unit ball; t = 0 the tetrahedron; t = 1/2 the octahedron.
    let v = json(&["shape", "shapes/superball.toml", "--set", "p=1", "--json"]);
    close(v["volume"].as_f64().unwrap(), 4.0 / 3.0 * PI, 1e-13, "p = 1");
    let v = json(&["shape", "shapes/truncated_tetrahedron.toml", "--set", "t=0", "--json"]);
    close(v["volume"].as_f64().unwrap(), 8.0 * 3f64.sqrt() / 27.0, 1e-13, "t = 0");
    assert_eq!(v["vertices"].as_array().unwrap().len(), 4);
    let v = json(&["shape", "shapes/truncated_tetrahedron.toml", "--set", "t=0.5", "--json"]);
    close(v["volume"].as_f64().unwrap(), 4.0 / 3.0, 1e-13, "t = 1/2");
    assert_eq!(v["params"]["t"], 0.5);
    let out = densest(&["shape", "shapes/cube.toml", "--set", "t=0.2"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("shapes/cube.toml: --set t: unknown parameter"), "{stderr}");
    // The table names what the JSON does.
    let out = densest(&["shape", "shapes/rhombic_dodecahedron.toml"]);
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("volume               15.9999999999999")
            || table.contains("volume               16.0000000000000")
    );
    assert!(table.contains("faces                12"), "{table}");
}

/// `densest overlap A B --poses` with these pose lines: its stdout, or the
/// error and exit code.
fn overlap(a: &str, b: &str, poses: &str, extra: &[&str]) -> std::process::Output {
    let tmp = tempfile::Builder::new().prefix("densest-poses3-").tempdir().unwrap();
    let path = tmp.path().join("poses.txt");
    std::fs::write(&path, poses).unwrap();
    let mut args = vec!["overlap", a, b, "--poses", path.to_str().unwrap()];
    args.extend_from_slice(extra);
    densest(&args)
}

fn answers(a: &str, b: &str, poses: &str) -> String {
    let out = overlap(a, b, poses, &[]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn overlap_of_solids_at_known_poses() {
    let cube = "shapes/cube.toml";
    let edge = 2.0 / 3f64.sqrt();
    let line = |d: [f64; 3], q: [f64; 4]| {
        format!("{},{},{},{},{},{},{}\n", d[0], d[1], d[2], q[0], q[1], q[2], q[3])
    };
    let id = [1.0, 0.0, 0.0, 0.0];
    // Face to face just apart and just overlapping, along each axis.
    let mut poses = String::from("# dx,dy,dz,qw,qx,qy,qz\n");
    for axis in 0..3 {
        for factor in [1.0 + 1e-9, 1.0 - 1e-9] {
            let mut d = [0.0; 3];
            d[axis] = edge * factor;
            poses += &line(d, id);
        }
    }
    assert_eq!(answers(cube, cube, &poses), "0\n1\n0\n1\n0\n1\n");
    // B turned 45° about z: its half-diagonal (√2/√3) faces A's face (1/√3); the quaternion
    // scaled by 3, or negated, is the same turn.
    let (c, s) = ((PI / 8.0).cos(), (PI / 8.0).sin());
    let touch = (1.0 + 2f64.sqrt()) / 3f64.sqrt();
    let poses = [
        line([touch * (1.0 + 1e-9), 0.0, 0.0], [c, 0.0, 0.0, s]),
        line([touch * (1.0 - 1e-9), 0.0, 0.0], [c, 0.0, 0.0, s]),
        line([touch * (1.0 - 1e-9), 0.0, 0.0], [3.0 * c, 0.0, 0.0, 3.0 * s]),
        line([touch * (1.0 + 1e-9), 0.0, 0.0], [-c, 0.0, 0.0, -s]),
        // Unturned at the same distance: a gap of √2/√3 − 1/√3.
        line([touch * (1.0 - 1e-9), 0.0, 0.0], id),
    ]
    .concat();
    assert_eq!(answers(cube, cube, &poses), "0\n1\n1\n0\n0\n");
    let sphere = "shapes/sphere.toml";
    let poses =
        [line([2.0 + 1e-9, 0.0, 0.0], id), line([0.0, 2.0 - 1e-9, 0.0], [0.3, 0.4, 0.5, 0.6])].concat();
    assert_eq!(answers(sphere, sphere, &poses), "0\n1\n");
    // Sphere (radius 1) against the cube's face: contact at 1 + 1/√3.
    let t = 1.0 + 1.0 / 3f64.sqrt();
    let poses = [line([0.0, 0.0, t * (1.0 + 1e-9)], id), line([0.0, 0.0, t * (1.0 - 1e-9)], id)].concat();
    assert_eq!(answers(cube, sphere, &poses), "0\n1\n");
    let out = overlap(cube, sphere, &poses, &["--bench", "3"]);
    let ns: f64 = String::from_utf8_lossy(&out.stdout).trim().parse().unwrap();
    assert!(ns > 0.0 && ns.is_finite());
}

#[test]
fn bad_pose_lines_and_mixed_dimensions_are_refused() {
    let cube = "shapes/cube.toml";
    let refused = |a: &str, b: &str, poses: &str, want: &str| {
        let out = overlap(a, b, poses, &[]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{poses:?}: {stderr}");
        assert!(stderr.contains(want) && !stderr.contains("panicked"), "{poses:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    };
    // A 2D pose line among 3D ones.
    refused(cube, cube, "3,0,0,1,0,0,0\n0.1,0.2,0.3\n", "line 2: expected dx,dy,dz,qw,qx,qy,qz");
    refused(cube, cube, "3,0,0,0,0,0,0\n", "line 1: the quaternion qw,qx,qy,qz is zero");
    refused(cube, cube, "# x\n3,0,0,1,nan,0,0\n", "line 2: qx = \"nan\" is not a finite number");
    refused(cube, cube, "3,0,0,inf,0,0,0\n", "line 1: qw = \"inf\" is not a finite number");
    // 2D shapes with 3D poses, and a 2D shape with a solid.
    refused(
        "shapes/pentagon.toml",
        "shapes/pentagon.toml",
        "3,0,0,1,0,0,0\n",
        "line 1: expected dx,dy,dtheta",
    );
    refused(cube, "shapes/pentagon.toml", "3,0,0\n", "overlap needs two shapes of one dimension");
    // A tiny quaternion is still a turn.
    assert_eq!(answers(cube, cube, "0.5,0,0,1e-200,0,0,1e-200\n"), "1\n");
}

#[test]
fn commands_that_search_refuse_solids_in_one_line() {
    let refusal = "3D search is not built yet";
    for args in [
        vec!["run", "shapes/cube.toml", "--seeds", "1", "--out", "target/test-out/solids-run"],
        vec!["lattice", "--shape", "shapes/sphere.toml", "--lattice", "sc", "--aspect", "1"],
        vec![
            "sweep",
            "shapes/superball.toml",
            "--param",
            "k=0.1,0.2",
            "--basis",
            "1",
            "--out",
            "target/test-out/solids-sweep",
        ],
    ] {
        let out = densest(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(refusal) && stderr.lines().count() == 1, "{args:?}: {stderr}");
    }
}
