//! `densest shape FILE [--set key=value] [--json]`.

use crate::input::shape_file::{edge_to_spec, load_shape, parse_sets};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `densest shape`.
#[derive(Args, Debug)]
pub struct ShapeArgs {
    /// Shape file (TOML).
    file: PathBuf,
    /// Override a parameter of the file, e.g. `--set k=0.3`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Prints the shape's exact properties.
pub fn run(args: ShapeArgs) -> Result<ExitCode> {
    let sets = parse_sets(&args.sets)?;
    let loaded = load_shape(&args.file, &sets)?;
    let s = &loaded.shape;
    if args.json {
        let params: serde_json::Map<String, serde_json::Value> =
            loaded.params.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect();
        let edges: Vec<_> = s.edges().map(|e| edge_to_spec(&e)).collect();
        let out = serde_json::json!({
            "name": s.label(),
            "family": loaded.family,
            "params": params,
            "area": s.area(),
            "centroid": [0.0, 0.0],
            "circumradius": s.circumradius(),
            "inradius": s.inradius(),
            "perimeter": s.perimeter(),
            "convex": s.is_convex(),
            "centrally_symmetric": s.is_centrally_symmetric(),
            "edges": edges,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("shape                {}", s.label());
        println!("family               {}", loaded.family);
        if let Some(src) = &loaded.source {
            println!("source               {src}");
        }
        for (k, v) in &loaded.params {
            println!("  {k:<18} {v}");
        }
        println!("area                 {:.15}", s.area());
        println!("centroid             (0, 0)  (edges are given about it)");
        println!("circumradius         {:.15}", s.circumradius());
        println!("inradius             {:.15}", s.inradius());
        println!("perimeter            {:.15}", s.perimeter());
        println!("convex               {}", s.is_convex());
        println!("centrally symmetric  {}", s.is_centrally_symmetric());
        println!("edges                {}", s.edges().count());
        for (i, e) in s.edges().enumerate() {
            println!("  {:>3}  {}", i + 1, serde_json::to_string(&edge_to_spec(&e))?);
        }
    }
    Ok(ExitCode::SUCCESS)
}
