//! `densest convert --gsd` and `densest run --gsd`: a GSD file whose float32
//! chunks agree with the exact f64 values kept beside them. (CI also reads
//! the file with the `gsd` Python package: tests/ci/gsd_readback.py.)

use crate::util::{densest, root};
use hoomd_gsd::file_layer::{GsdFile, Mode};

#[test]
fn a_converted_packing_reads_back_with_its_box_positions_and_shape() {
    let out = root().join("target/test-gsd/octagon.gsd");
    let _ = std::fs::remove_file(&out);
    let run = densest(&["convert", "runs/bench/octagon_N4_jammed.json", "--gsd", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let f = GsdFile::open(&out, Mode::Read).expect("open the GSD file");
    assert_eq!(f.schema(), "hoomd");
    let n: Vec<u32> = f.iter_scalars(0, "particles/N").unwrap().collect();
    assert_eq!(n, [4]);
    let dims: Vec<u8> = f.iter_scalars(0, "configuration/dimensions").unwrap().collect();
    assert_eq!(dims, [2]);
    let bx: Vec<f32> = f.iter_scalars(0, "configuration/box").unwrap().collect();
    let exact: Vec<[f64; 2]> = f.iter_arrays(0, "log/densest/box_f64").unwrap().collect();
    assert_eq!(exact[0][1], 0.0, "first box vector along x");
    assert!((bx[0] as f64 - exact[0][0]).abs() < 1e-6 && (bx[1] as f64 - exact[1][1]).abs() < 1e-6);
    // The cell area is that of the packing file's lattice.
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("runs/bench/octagon_N4_jammed.json")).unwrap(),
    )
    .unwrap();
    let l = &json["lattice"];
    let det = l[0][0].as_f64().unwrap() * l[1][1].as_f64().unwrap()
        - l[0][1].as_f64().unwrap() * l[1][0].as_f64().unwrap();
    assert!((exact[0][0] * exact[1][1] - det.abs()).abs() < 1e-12 * det.abs());
    let pos: Vec<[f32; 3]> = f.iter_arrays(0, "particles/position").unwrap().collect();
    let pos64: Vec<[f64; 2]> = f.iter_arrays(0, "log/densest/position_f64").unwrap().collect();
    assert_eq!(pos.len(), 4);
    for (p, q) in pos.iter().zip(&pos64) {
        assert!((p[0] as f64 - q[0]).abs() < 1e-6 && (p[1] as f64 - q[1]).abs() < 1e-6 && p[2] == 0.0);
    }
    let shapes: Vec<[i8; 65_536]> = f.iter_arrays(0, "particles/type_shapes").unwrap().collect();
    let text: Vec<u8> = shapes[0].iter().take_while(|&&c| c != 0).map(|&c| c as u8).collect();
    let shape: serde_json::Value = serde_json::from_slice(&text).unwrap();
    assert_eq!(shape["type"], "Polygon");
    assert_eq!(shape["vertices"].as_array().unwrap().len(), 8, "an octagon has 8 vertices");
}

#[test]
fn converting_a_bad_packing_names_the_file() {
    let run =
        densest(&["convert", "tests/inputs/bad/packing_parallel.json", "--gsd", "target/test-gsd/bad.gsd"]);
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert!(err.contains("tests/inputs/bad/packing_parallel.json") && err.contains("parallel"), "{err}");
}

/// The shape of a packing file, rebuilt from its stored edges.
fn shape_of(json: &serde_json::Value) -> densest_shapes::Shape {
    use densest_shapes::{Arc, Edge, Segment, Vec2};
    let v = |p: &serde_json::Value| Vec2::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
    let mut boundary = Vec::new();
    let mut spikes = Vec::new();
    for e in json["shape"]["edges"].as_array().unwrap() {
        let seg = Segment { from: v(&e["from"]), to: v(&e["to"]) };
        match e["kind"].as_str().unwrap() {
            "segment" => boundary.push(Edge::Segment(seg)),
            "spike" => spikes.push(seg),
            _ => boundary.push(Edge::Arc(Arc::new(
                v(&e["center"]),
                e["radius"].as_f64().unwrap(),
                seg.from,
                seg.to,
                e["ccw"].as_bool().unwrap(),
            ))),
        }
    }
    densest_shapes::Shape::new("file", boundary, spikes).unwrap()
}

/// Overlapping pairs of the packing that the float32 chunks of frame 0
/// describe (box `[Lx, Ly, Lz, xy, ..]`, positions, orientations as turns
/// about z), re-read and checked with the exact predicate.
fn float32_overlaps(f: &GsdFile, shape: &densest_shapes::Shape) -> usize {
    float32_overlaps_at(f, 0, shape)
}

/// [`float32_overlaps`] of frame `frame` (every chunk read from that frame).
fn float32_overlaps_at(f: &GsdFile, frame: u64, shape: &densest_shapes::Shape) -> usize {
    use densest_shapes::Vec2;
    let bx: Vec<f32> = f.iter_scalars(frame, "configuration/box").unwrap().collect();
    let [lx, ly, lz, xy, ..] = [bx[0], bx[1], bx[2], bx[3]].map(f64::from);
    assert_eq!(lz, 0.0, "a 2D box has Lz = 0");
    let lattice = nalgebra::Matrix2::new(lx, xy * ly, 0.0, ly);
    let inv = lattice.try_inverse().unwrap();
    let pos: Vec<[f32; 3]> = f.iter_arrays(frame, "particles/position").unwrap().collect();
    let quat: Vec<[f32; 4]> = f.iter_arrays(frame, "particles/orientation").unwrap().collect();
    let packing = densest_asc::Packing {
        lattice,
        frac: pos.iter().map(|p| inv * Vec2::new(f64::from(p[0]), f64::from(p[1]))).collect(),
        angle: quat.iter().map(|q| 2.0 * f64::from(q[3]).atan2(f64::from(q[0]))).collect(),
    };
    let mut count = 0;
    densest_asc::Neighbourhood::new(&packing, shape.circumradius()).for_each_pair(|_, _, pose| {
        count += usize::from(densest_shapes::overlaps(shape, shape, &pose));
    });
    count
}

#[test]
fn the_float32_values_are_overlap_free_once_the_box_is_scaled_out() {
    // Rounded to float32 unscaled, these records overlap (pairs in brackets).
    for (record, unscaled) in [
        ("polygons/workspace/sides5_N1-6", 6),
        ("curved_triangles/workspace/k0.3_N1-6", 7),
        ("concave_triangles/workspace/k_prime0.27_N1-6", 4),
    ] {
        let src = root().join(format!("runs/records/{record}/best.json"));
        let out = root().join(format!("target/test-gsd/{}.gsd", record.replace('/', "_")));
        let run = densest(&["convert", src.to_str().unwrap(), "--gsd", out.to_str().unwrap()]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&src).unwrap()).unwrap();
        let shape = shape_of(&json);
        let f = GsdFile::open(&out, Mode::Read).unwrap();
        assert_eq!(float32_overlaps(&f, &shape), 0, "{record}: the float32 values overlap");
        let before: Vec<u64> = f.iter_scalars(0, "log/densest/unscaled_float32_overlaps").unwrap().collect();
        assert_eq!(before, [unscaled], "{record}");
        let scale: Vec<f64> = f.iter_scalars(0, "log/densest/scale").unwrap().collect();
        assert!(scale[0] > 1.0 && scale[0] < 1.0 + 1e-6, "{record}: scale {}", scale[0]);
        // The box is the exact one times the scale, to float32 rounding.
        let bx: Vec<f32> = f.iter_scalars(0, "configuration/box").unwrap().collect();
        let exact: Vec<[f64; 2]> = f.iter_arrays(0, "log/densest/box_f64").unwrap().collect();
        assert!((f64::from(bx[0]) - scale[0] * exact[0][0]).abs() <= 1e-7 * exact[0][0]);
    }
}

#[test]
fn a_densest_gsd_file_verifies_and_starts_a_run() {
    let gsd = root().join("target/test-gsd/octagon_start.gsd");
    let run = densest(&["convert", "runs/bench/octagon_N4_jammed.json", "--gsd", gsd.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let verify = densest(&["verify", gsd.to_str().unwrap()]);
    assert!(verify.status.success(), "{}", String::from_utf8_lossy(&verify.stdout));
    let dir = root().join("target/test-gsd/start");
    std::fs::create_dir_all(&dir).unwrap();
    let run_file = dir.join("octagon_from_gsd.toml");
    std::fs::write(
        &run_file,
        format!(
            "shape = \"{}\"\nbasis = 4\nseeds = 1\nquenches = 1\npolish = false\n[start]\npacking = \"{}\"\n\
             [main]\nmax_cycles = 20\n[fine_tune]\nenabled = false\n",
            root().join("shapes/octagon.toml").display(),
            gsd.display()
        ),
    )
    .unwrap();
    let run = densest(&["run", run_file.to_str().unwrap(), "--json"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let out: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let phi = out["best"]["phi"].as_f64().unwrap();
    assert!(phi > 0.9, "a jammed octagon start stays dense: {phi}");
}

#[test]
fn a_billiards_packing_is_written_as_gsd_by_billiards_and_by_convert() {
    let dir = root().join("target/test-gsd/billiards");
    let direct = dir.join("direct.gsd");
    let converted = dir.join("converted.gsd");
    let run = densest(&[
        "billiards",
        "--container",
        "hexagon",
        "--n",
        "40",
        "--seeds",
        "1",
        "--out",
        dir.to_str().unwrap(),
        "--gsd",
        direct.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let conv =
        densest(&["convert", dir.join("best.json").to_str().unwrap(), "--gsd", converted.to_str().unwrap()]);
    assert!(conv.status.success(), "{}", String::from_utf8_lossy(&conv.stderr));
    assert_eq!(
        std::fs::read(&direct).unwrap(),
        std::fs::read(&converted).unwrap(),
        "the same file both ways"
    );
    let f = GsdFile::open(&direct, Mode::Read).unwrap();
    let bx: Vec<f32> = f.iter_scalars(0, "configuration/box").unwrap().collect();
    let [lx, ly, lz, xy] = [bx[0], bx[1], bx[2], bx[3]].map(f64::from);
    assert_eq!(lz, 0.0);
    // The hexagon's periodic cell: √3 by 3/2, tilted by 1/√3, scaled out a little.
    assert!(
        (lx - 3f64.sqrt()).abs() < 1e-5 && (ly - 1.5).abs() < 1e-5 && (xy - 3f64.sqrt().recip()).abs() < 1e-6
    );
    let pos: Vec<[f32; 3]> = f.iter_arrays(0, "particles/position").unwrap().collect();
    let d: Vec<f32> = f.iter_scalars(0, "particles/diameter").unwrap().collect();
    assert_eq!((pos.len(), d.len()), (40, 40));
    assert_float32_disks_apart(&f, 0);
}

/// Asserts that no two float32 disks of `frame` (of a periodic container)
/// overlap, minimum images in the float32 box.
fn assert_float32_disks_apart(f: &GsdFile, frame: u64) {
    let bx: Vec<f32> = f.iter_scalars(frame, "configuration/box").unwrap().collect();
    let [lx, ly, xy] = [bx[0], bx[1], bx[3]].map(f64::from);
    let pos: Vec<[f32; 3]> = f.iter_arrays(frame, "particles/position").unwrap().collect();
    let d: Vec<f32> = f.iter_scalars(frame, "particles/diameter").unwrap().collect();
    let cell = densest_billiards::Frame {
        origin: [0.0, 0.0],
        basis: [[lx, 0.0], [xy * ly, ly]],
        periodic: [true, true],
    };
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            let v = cell.min_image([
                f64::from(pos[j][0]) - f64::from(pos[i][0]),
                f64::from(pos[j][1]) - f64::from(pos[i][1]),
            ]);
            let reach = 0.5 * (f64::from(d[i]) + f64::from(d[j]));
            assert!(
                v[0].hypot(v[1]) >= reach * (1.0 - 1e-12),
                "frame {frame}: float32 disks {i} and {j} overlap"
            );
        }
    }
}

#[test]
fn billiards_writes_its_best_seeds_growth_as_a_trajectory() {
    let dir = root().join("target/test-gsd/billiards-trajectory");
    let (single, traj) = (dir.join("single.gsd"), dir.join("trajectory.gsd"));
    let run = |gsd: &std::path::Path, extra: &[&str]| -> serde_json::Value {
        let mut args =
            vec!["billiards", "--container", "hexagon", "--n", "40", "--seeds", "1", "--restarts", "1"];
        args.extend(["--window", "5000", "--gsd", gsd.to_str().unwrap(), "--json"]);
        args.extend(extra);
        let run = densest(&args);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        serde_json::from_slice(&run.stdout).unwrap()
    };
    let alone = run(&single, &[]);
    let every = 4;
    let with = run(&traj, &["--trajectory", &every.to_string()]);
    let best = &with["best"];
    assert_eq!(alone["best"]["disks"], best["disks"], "the same search either way");
    let collisions = best["collisions"].as_u64().unwrap();
    let runs = with["runs"][0]["run_phis"].as_array().unwrap().len() as i64;
    let f = GsdFile::open(&traj, Mode::Read).unwrap();
    let frames = f.n_frames();
    assert!(frames > 1, "{frames} frames");
    // A frame every 4 windows of 5000 collisions (a run may end within a
    // window), then the best packing.
    let windows = (collisions / 5000) as i64;
    assert!(
        (frames as i64 - 1 - windows / every).abs() <= runs,
        "{frames} frames for {collisions} collisions in {runs} runs"
    );
    let mut steps = Vec::new();
    for k in 0..frames {
        let bx: Vec<f32> = f.iter_scalars(k, "configuration/box").unwrap().collect();
        assert_eq!(bx[2], 0.0, "frame {k}: Lz = 0");
        assert_float32_disks_apart(&f, k);
        let step: Vec<u64> = f.iter_scalars(k, "configuration/step").unwrap().collect();
        let logged: Vec<u64> = f.iter_scalars(k, "log/densest/collisions").unwrap().collect();
        assert_eq!(step, logged, "frame {k}");
        steps.push(step[0]);
    }
    assert!(steps.windows(2).all(|w| w[0] <= w[1]), "{steps:?}");
    assert_eq!(*steps.last().unwrap(), collisions);
    // The disks grow in the fixed periodic cell.
    let diameter =
        |k: u64| -> f32 { f.iter_scalars::<f32>(k, "particles/diameter").unwrap().next().unwrap() };
    assert!(diameter(0) < diameter(frames - 1));
    // The last frame is the one-frame export (the JSON differs in its timings).
    let (last, g) = (frames - 1, GsdFile::open(&single, Mode::Read).unwrap());
    let f32s = |h: &GsdFile, k: u64, name: &str| -> Vec<f32> { h.iter_scalars(k, name).unwrap().collect() };
    let f64s = |h: &GsdFile, k: u64, name: &str| -> Vec<f64> { h.iter_scalars(k, name).unwrap().collect() };
    for name in ["configuration/box", "particles/diameter"] {
        assert_eq!(f32s(&f, last, name), f32s(&g, 0, name), "{name}");
    }
    for name in ["log/densest/box_f64", "log/densest/radius_f64", "log/densest/scale", "log/densest/phi"] {
        assert_eq!(f64s(&f, last, name), f64s(&g, 0, name), "{name}");
    }
    let rows3 =
        |h: &GsdFile, k: u64| -> Vec<[f32; 3]> { h.iter_arrays(k, "particles/position").unwrap().collect() };
    assert_eq!(rows3(&f, last), rows3(&g, 0));
    let rows2 = |h: &GsdFile, k: u64| -> Vec<[f64; 2]> {
        h.iter_arrays(k, "log/densest/position_f64").unwrap().collect()
    };
    assert_eq!(rows2(&f, last), rows2(&g, 0));
    let json: serde_json::Value =
        serde_json::from_str(&f.read_string(last, "log/densest/billiards_json").unwrap()).unwrap();
    assert_eq!(json["best"]["disks"], best["disks"]);
    assert_eq!(f.read_string(0, "log/densest/billiards_json").unwrap(), "null");
}

#[test]
fn a_float32_gsd_frame_from_another_program_starts_a_run() {
    // Only the HOOMD chunks, as HOOMD-blue or the gsd package would write them.
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("runs/bench/octagon_N4_jammed.json")).unwrap(),
    )
    .unwrap();
    let ours = root().join("target/test-gsd/octagon_ours.gsd");
    let run = densest(&["convert", "runs/bench/octagon_N4_jammed.json", "--gsd", ours.to_str().unwrap()]);
    assert!(run.status.success());
    let src = GsdFile::open(&ours, Mode::Read).unwrap();
    let bx: Vec<f32> = src.iter_scalars(0, "configuration/box").unwrap().collect();
    let pos: Vec<[f32; 3]> = src.iter_arrays(0, "particles/position").unwrap().collect();
    let quat: Vec<[f32; 4]> = src.iter_arrays(0, "particles/orientation").unwrap().collect();
    let foreign = root().join("target/test-gsd/octagon_foreign.gsd");
    let _ = std::fs::remove_file(&foreign);
    {
        let mut f = GsdFile::create(&foreign, "test", "hoomd", (1, 4)).unwrap();
        f.write_scalars("configuration/dimensions", [2u8]).unwrap();
        f.write_scalars("configuration/box", bx.iter().copied()).unwrap();
        f.write_scalars("particles/N", [4u32]).unwrap();
        f.write_arrays("particles/position", pos.iter().copied()).unwrap();
        f.write_arrays("particles/orientation", quat.iter().copied()).unwrap();
        f.end_frame().unwrap();
        f.sync_all().unwrap();
    }
    let verify = densest(&["verify", foreign.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&verify.stderr);
    assert_eq!(verify.status.code(), Some(2));
    assert!(err.contains("no log/densest/packing_json"), "{err}");
    let dir = root().join("target/test-gsd/start");
    std::fs::create_dir_all(&dir).unwrap();
    let run_file = dir.join("octagon_from_foreign_gsd.toml");
    std::fs::write(
        &run_file,
        format!(
            "shape = \"{}\"\nbasis = 4\nseeds = 1\nquenches = 1\npolish = false\n[start]\npacking = \"{}\"\n\
             [main]\nmax_cycles = 20\n[fine_tune]\nenabled = false\n",
            root().join("shapes/octagon.toml").display(),
            foreign.display()
        ),
    )
    .unwrap();
    let run = densest(&["run", run_file.to_str().unwrap(), "--json"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let out: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let phi = out["best"]["phi"].as_f64().unwrap();
    let stated = json["phi"].as_f64().unwrap();
    assert!(
        phi > stated - 1e-4,
        "the float32 start is the jammed packing, scaled by ~1e-7: {phi} vs {stated}"
    );
}

#[test]
fn a_run_writes_its_best_seeds_compression_as_a_trajectory() {
    // A short pentagon search at N = 1 and 2: the double lattice at N = 2,
    // whose seeds also quench supercells of the best N = 1 packing, wins.
    let dir = root().join("target/test-gsd/trajectory");
    std::fs::create_dir_all(&dir).unwrap();
    let run_file = dir.join("pentagon_short.toml");
    std::fs::write(
        &run_file,
        format!(
            "shape = \"{}\"\nbasis = 2\nseeds = 2\nquenches = 2\nstart_density = 0.3\n[main]\nmax_cycles = 300\n",
            root().join("shapes/pentagon.toml").display()
        ),
    )
    .unwrap();
    let (single, traj) = (dir.join("single.gsd"), dir.join("trajectory.gsd"));
    let run = |out: &str, gsd: &std::path::Path, extra: &[&str]| -> serde_json::Value {
        let out = dir.join(out);
        let mut args = vec!["run", run_file.to_str().unwrap(), "--out", out.to_str().unwrap()];
        args.extend(["--gsd", gsd.to_str().unwrap(), "--json"]);
        args.extend(extra);
        let run = densest(&args);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        serde_json::from_slice(&run.stdout).unwrap()
    };
    let alone = run("single", &single, &[]);
    let every = 40;
    let with = run("trajectory", &traj, &["--trajectory", &every.to_string()]);
    assert_eq!(alone["best"], with["best"], "the same search either way");
    let best = &with["best"];
    assert_eq!(best["basis"], 2, "{best}");
    let cycles = with["runs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["seed"] == best["seed"] && r["basis"] == best["basis"])
        .unwrap()["cycles"]
        .as_u64()
        .unwrap();
    let f = GsdFile::open(&traj, Mode::Read).unwrap();
    let frames = f.n_frames();
    assert!(frames > 1, "{frames} frames");
    // A frame every 40 cycles, then the best packing.
    assert!((frames as i64 - 1 - (cycles / every) as i64).abs() <= 1, "{frames} frames for {cycles} cycles");
    let shape = shape_of(best);
    let area_per_particle = |k: u64| {
        let bx: Vec<f32> = f.iter_scalars(k, "configuration/box").unwrap().collect();
        let n: Vec<u32> = f.iter_scalars(k, "particles/N").unwrap().collect();
        f64::from(bx[0]) * f64::from(bx[1]) / f64::from(n[0])
    };
    let mut steps = Vec::new();
    for k in 0..frames {
        let bx: Vec<f32> = f.iter_scalars(k, "configuration/box").unwrap().collect();
        assert_eq!(bx[2], 0.0, "frame {k}: Lz = 0");
        assert_eq!(float32_overlaps_at(&f, k, &shape), 0, "frame {k}: the float32 values overlap");
        let step: Vec<u64> = f.iter_scalars(k, "configuration/step").unwrap().collect();
        let cycle: Vec<u64> = f.iter_scalars(k, "log/densest/cycle").unwrap().collect();
        assert_eq!(step, cycle, "frame {k}");
        steps.push(step[0]);
        let phi: Vec<f64> = f.iter_scalars(k, "log/densest/phi").unwrap().collect();
        assert!(phi[0] > 0.0 && phi[0] <= best["phi"].as_f64().unwrap(), "frame {k}: φ {}", phi[0]);
    }
    assert!(steps.windows(2).all(|w| w[0] < w[1]), "{steps:?}");
    assert_eq!(steps[0], every);
    assert_eq!(*steps.last().unwrap(), cycles);
    assert!(area_per_particle(0) > area_per_particle(frames - 1), "the box shrinks");
    // The last frame is the one-frame export.
    let last = frames - 1;
    let g = GsdFile::open(&single, Mode::Read).unwrap();
    assert_eq!(g.n_frames(), 1);
    assert_eq!(f.read_string(last, "log/densest/phase").unwrap(), "final");
    assert_eq!(
        f.read_string(last, "log/densest/packing_json").unwrap(),
        g.read_string(0, "log/densest/packing_json").unwrap()
    );
    let f32s = |h: &GsdFile, k: u64, name: &str| -> Vec<f32> { h.iter_scalars(k, name).unwrap().collect() };
    let f64s = |h: &GsdFile, k: u64, name: &str| -> Vec<f64> { h.iter_scalars(k, name).unwrap().collect() };
    assert_eq!(f32s(&f, last, "configuration/box"), f32s(&g, 0, "configuration/box"));
    for name in ["log/densest/theta_f64", "log/densest/rotation", "log/densest/scale", "log/densest/phi"] {
        assert_eq!(f64s(&f, last, name), f64s(&g, 0, name), "{name}");
    }
    let rows3 =
        |h: &GsdFile, k: u64| -> Vec<[f32; 3]> { h.iter_arrays(k, "particles/position").unwrap().collect() };
    let rows4 = |h: &GsdFile, k: u64| -> Vec<[f32; 4]> {
        h.iter_arrays(k, "particles/orientation").unwrap().collect()
    };
    let rows2 =
        |h: &GsdFile, k: u64, name: &str| -> Vec<[f64; 2]> { h.iter_arrays(k, name).unwrap().collect() };
    assert_eq!(rows3(&f, last), rows3(&g, 0));
    assert_eq!(rows4(&f, last), rows4(&g, 0));
    for name in ["log/densest/box_f64", "log/densest/position_f64"] {
        assert_eq!(rows2(&f, last, name), rows2(&g, 0, name), "{name}");
    }
    let shapes =
        |h: &GsdFile| -> Vec<[i8; 65_536]> { h.iter_arrays(0, "particles/type_shapes").unwrap().collect() };
    assert!(shapes(&f) == shapes(&g), "the same particles/type_shapes");
    // The trajectory starts a run and verifies as its best packing.
    let verify = densest(&["verify", traj.to_str().unwrap()]);
    assert!(verify.status.success(), "{}", String::from_utf8_lossy(&verify.stdout));
}

#[test]
fn a_trajectory_needs_a_gsd_file_and_a_positive_period() {
    for args in [vec!["--trajectory", "10"], vec!["--gsd", "target/test-gsd/x.gsd", "--trajectory", "0"]] {
        let mut all = vec!["run", "tests/inputs/octagon_short.toml", "--out", "target/test-out/traj-bad"];
        all.extend(&args);
        let run = densest(&all);
        let err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("--trajectory") || err.contains("--gsd"), "{args:?}: {err}");
    }
}
