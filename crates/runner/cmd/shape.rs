//! `densest shape FILE [--set key=value] [--json]`.

use crate::input::shape_file::{
    AnyShape, LoadedShape, LoadedSolid, edge_to_spec, load_any_shape, parse_sets,
};
use anyhow::Result;
use clap::Args;
use densest_solids::Solid;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `densest shape`.
#[derive(Args, Debug)]
pub struct ShapeArgs {
    /// Shape file (TOML): a 2D shape or a solid.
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
    match load_any_shape(&args.file, &sets)? {
        AnyShape::Plane(loaded) => print_plane(&loaded, args.json)?,
        AnyShape::Space(loaded) => print_space(&loaded, args.json)?,
    }
    Ok(ExitCode::SUCCESS)
}

/// The 2D shape's properties, as a table or JSON.
fn print_plane(loaded: &LoadedShape, json: bool) -> Result<()> {
    let s = &loaded.shape;
    if json {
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
    Ok(())
}

/// The solid's properties, as a table or JSON (`dim` = 3); vertices and
/// faces for polyhedra.
fn print_space(loaded: &LoadedSolid, json: bool) -> Result<()> {
    let s = &loaded.solid;
    let polyhedron = match s {
        Solid::Polyhedron(p) => Some(p),
        _ => None,
    };
    let vertices: Vec<[f64; 3]> =
        polyhedron.map(|p| p.vertices().iter().map(|v| [v.x, v.y, v.z]).collect()).unwrap_or_default();
    if json {
        let params: serde_json::Map<String, serde_json::Value> =
            loaded.params.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect();
        let mut out = serde_json::json!({
            "name": loaded.name,
            "dim": 3,
            "family": loaded.family,
            "params": params,
            "volume": s.volume(),
            "surface_area": s.surface_area(),
            "centroid": [0.0, 0.0, 0.0],
            "circumradius": s.circumradius(),
            "inradius": s.inradius(),
            "convex": true,
            "centrally_symmetric": s.is_centrally_symmetric(),
        });
        if let Some(name) = &loaded.solid_name {
            out["solid"] = serde_json::json!(name);
        }
        if let Some(p) = polyhedron {
            out["vertices"] = serde_json::json!(vertices);
            out["faces"] = serde_json::json!(p.faces());
        }
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!("shape                {}", loaded.name);
    println!("family               {}", loaded.family);
    if let Some(name) = &loaded.solid_name {
        println!("solid                {name}");
    }
    if let Some(src) = &loaded.source {
        println!("source               {src}");
    }
    for (k, v) in &loaded.params {
        println!("  {k:<18} {v}");
    }
    println!("dimension            3");
    println!("volume               {:.15}", s.volume());
    match s.surface_area() {
        Some(area) => println!("surface area         {area:.15}"),
        None => println!("surface area         (no closed form in densest yet)"),
    }
    println!("centroid             (0, 0, 0)  (vertices are given about it)");
    println!("circumradius         {:.15}", s.circumradius());
    println!("inradius             {:.15}", s.inradius());
    println!("convex               true");
    println!("centrally symmetric  {}", s.is_centrally_symmetric());
    if let Some(p) = polyhedron {
        println!("vertices             {}  (numbered from 0, as the faces use them)", vertices.len());
        for (i, v) in vertices.iter().enumerate() {
            println!("  {i:>3}  {}", serde_json::to_string(v)?);
        }
        println!("faces                {}", p.faces().len());
        for (i, f) in p.faces().iter().enumerate() {
            println!("  {:>3}  {}", i + 1, serde_json::to_string(f)?);
        }
    }
    Ok(())
}
