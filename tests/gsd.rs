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
