//! ParaView output: particle snapshots as legacy binary VTK PolyData files (one vertex per
//! particle, written with `vtkio`) with every per-particle field, and a `.pvd` time index.
//!
//! Point data: `id`, `phase`, `block`, `velocity` (m/s), `pressure` (Pa), `density`
//! (kg/m³), `h` (m), `mass` (kg/m), `interface` (0 bulk, 1 interface, 2 free surface,
//! 3 no fit), `kappa` (1/m), `normal`, `f_s` (surface-tension force per unit volume, N/m³).

use crate::results::write_atomic;
use solver::scheme::Simulation;
use solver::surface::Interface;
use std::path::Path;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataSet, PolyDataPiece, Version, VertexNumbers, Vtk,
};

fn vec3(v: impl Iterator<Item = (f64, f64)>) -> Vec<f64> {
    v.flat_map(|(x, y)| [x, y, 0.0]).collect()
}

/// The particles of `sim` as a VTK data set.
pub fn particles(sim: &Simulation, title: &str) -> Vtk {
    let f = &sim.fluid;
    let s = &sim.surface;
    let n = f.len();
    let st = |i: usize| s.flag.get(i).copied().unwrap_or(Interface::Bulk);
    let num = |i: usize, v: &Vec<f64>| v.get(i).copied().unwrap_or(0.0);
    let points = vec3(f.pos.iter().map(|p| (p.x, p.y)));
    let verts = VertexNumbers::Legacy {
        num_cells: n as u32,
        vertices: (0..n as u32).flat_map(|i| [1, i]).collect(),
    };
    let scalar = |name: &str, data: Vec<f64>| Attribute::scalars(name, 1).with_data(data);
    let data = Attributes {
        point: vec![
            Attribute::scalars("id", 1)
                .with_data(f.id.iter().map(|&v| v as i32).collect::<Vec<i32>>()),
            Attribute::scalars("phase", 1)
                .with_data(f.phase.iter().map(|&v| v as i32).collect::<Vec<i32>>()),
            Attribute::scalars("block", 1)
                .with_data(f.block.iter().map(|&v| v as i32).collect::<Vec<i32>>()),
            Attribute::vectors("velocity").with_data(vec3(f.vel.iter().map(|v| (v.x, v.y)))),
            scalar("pressure", f.p.clone()),
            scalar("density", f.rho.clone()),
            scalar("h", f.h.clone()),
            scalar("mass", f.mass.clone()),
            Attribute::scalars("interface", 1)
                .with_data((0..n).map(|i| st(i) as i32).collect::<Vec<i32>>()),
            scalar("kappa", (0..n).map(|i| num(i, &s.kappa)).collect()),
            Attribute::vectors("normal").with_data(vec3((0..n).map(|i| {
                let v = s.normal.get(i).copied().unwrap_or_default();
                (v.x, v.y)
            }))),
            Attribute::vectors("f_s").with_data(vec3((0..n).map(|i| {
                let a = s.accel.get(i).copied().unwrap_or_default() * f.rho[i];
                (a.x, a.y)
            }))),
        ],
        cell: vec![],
    };
    Vtk {
        version: Version::new_legacy(3, 0),
        title: title.to_string(),
        byte_order: ByteOrder::BigEndian,
        file_path: None,
        data: DataSet::inline(PolyDataPiece {
            points: points.into(),
            verts: Some(verts),
            data,
            ..Default::default()
        }),
    }
}

/// Writes `dir/vtk/particles_NNNNNN.vtk` for output number `k` and rewrites the `.pvd` index
/// from `index` (time, file name), atomically.
pub fn write(
    dir: &Path,
    sim: &Simulation,
    title: &str,
    k: usize,
    index: &mut Vec<(f64, String)>,
) -> Result<(), String> {
    let vdir = dir.join("vtk");
    std::fs::create_dir_all(&vdir).map_err(|e| e.to_string())?;
    let name = format!("particles_{k:06}.vtk");
    let tmp = vdir.join(format!(".{name}.tmp"));
    particles(sim, title)
        .export_be(&tmp)
        .map_err(|e| format!("{}: {e:?}", tmp.display()))?;
    std::fs::rename(&tmp, vdir.join(&name)).map_err(|e| e.to_string())?;
    index.retain(|(_, f)| f != &name);
    index.push((sim.time, name));
    let mut pvd = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
    );
    for (t, f) in index.iter() {
        pvd.push_str(&format!(
            "<DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"vtk/{f}\"/>\n"
        ));
    }
    pvd.push_str("</Collection>\n</VTKFile>\n");
    write_atomic(&dir.join("particles.pvd"), pvd.as_bytes()).map_err(|e| e.to_string())
}
