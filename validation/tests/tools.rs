//! Fits the user's tools: ParaView files read back, sharded runs merge to one run.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_validation"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("validation-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The VTK files read back with vtkio hold every particle with its fields, equal to the CSV
/// snapshot of the same state, and the .pvd lists them with their times.
#[test]
fn vtk_snapshots_read_back() {
    use vtkio::model::{Attribute, DataSet, IOBuffer, Piece};
    let out = tmp("vtk");
    let case = "laplace-drop-coarse";
    let st = bin()
        .args([
            "run",
            case,
            "--profile",
            "quick",
            "--quiet",
            "--vtk",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.code().is_some());
    let dir = out.join(case);
    let pvd = std::fs::read_to_string(dir.join("particles.pvd")).unwrap();
    let files: Vec<&str> = pvd
        .split("file=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap())
        .collect();
    assert!(files.len() > 10, "{pvd}");
    for f in &files {
        assert!(dir.join(f).is_file(), "{f} listed but missing");
    }
    // The first file is the initial state: compare with snapshot_t0.csv.
    let vtk = vtkio::Vtk::import(dir.join(files[0])).expect("vtkio reads the file");
    let DataSet::PolyData { pieces, .. } = vtk.data else {
        panic!("not PolyData")
    };
    let Piece::Inline(piece) = &pieces[0] else {
        panic!("not inline")
    };
    let IOBuffer::F64(points) = &piece.points else {
        panic!("points not f64")
    };
    let names: Vec<String> = piece
        .data
        .point
        .iter()
        .map(|a| match a {
            Attribute::DataArray(d) => d.name.clone(),
            Attribute::Field { name, .. } => name.clone(),
        })
        .collect();
    for want in [
        "id",
        "phase",
        "velocity",
        "pressure",
        "density",
        "h",
        "interface",
        "kappa",
        "normal",
        "f_s",
    ] {
        assert!(names.iter().any(|n| n == want), "no `{want}` in {names:?}");
    }
    let mut rdr = csv::Reader::from_path(dir.join("snapshot_t0.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(points.len(), 3 * rows.len());
    let ids = piece.data.point.iter().find_map(|a| match a {
        Attribute::DataArray(d) if d.name == "id" => Some(d.data.clone()),
        _ => None,
    });
    let Some(IOBuffer::I32(ids)) = ids else {
        panic!("ids not i32")
    };
    for (k, id) in ids.iter().enumerate() {
        let row = &rows[*id as usize];
        assert_eq!(
            row[3].parse::<f64>().unwrap(),
            points[3 * k],
            "x of particle {id}"
        );
        assert_eq!(
            row[4].parse::<f64>().unwrap(),
            points[3 * k + 1],
            "y of particle {id}"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// `run --ensemble 3`: member 0 writes what a single run writes, bitwise; members 1 and 2
/// run from perturbed positions in `ensemble/member-K`; every check of `result.json` carries
/// the three values, member 0's first, and a verdict the members agree on or
/// `inconclusive`.
#[test]
fn an_ensemble_keeps_member_zero_bitwise_and_judges_each_check_by_all_members() {
    let case = "laplace-drop-coarse";
    let run = |out: &PathBuf, extra: &[&str]| {
        let st = bin()
            .args(["run", case, "--profile", "quick", "--quiet", "--out"])
            .arg(out)
            .args(extra)
            .status()
            .unwrap();
        assert!(matches!(st.code(), Some(0..=1)), "{st:?}");
    };
    let (single, ens) = (tmp("single"), tmp("ensemble"));
    run(&single, &[]);
    run(&ens, &["--ensemble", "3"]);
    for f in ["series.csv", "snapshot_final.csv"] {
        let a = std::fs::read(single.join(case).join(f)).unwrap();
        let b = std::fs::read(ens.join(case).join(f)).unwrap();
        assert!(a == b, "member 0's {f} differs from the single run's");
        let m1 = std::fs::read(ens.join(case).join("ensemble/member-1").join(f)).unwrap();
        assert!(m1 != a, "member 1's {f} equals member 0's: no perturbation");
        assert!(ens.join(case).join("ensemble/member-2").join(f).is_file());
    }
    let r: validation::results::CaseResult =
        serde_json::from_str(&std::fs::read_to_string(ens.join(case).join("result.json")).unwrap())
            .unwrap();
    let s: validation::results::CaseResult = serde_json::from_str(
        &std::fs::read_to_string(single.join(case).join("result.json")).unwrap(),
    )
    .unwrap();
    assert!(!r.checks.is_empty());
    for (c, one) in r.checks.iter().zip(&s.checks) {
        let spread = c.ensemble.as_ref().expect("the members' values");
        assert_eq!(spread.values.len(), 3);
        assert_eq!(spread.values[0].to_bits(), one.value.to_bits());
        let agree = spread.passed == 0 || spread.passed == 3;
        assert_eq!(c.inconclusive.is_none(), agree, "{}", c.id);
        if agree {
            assert_eq!(c.pass, spread.passed == 3, "{}", c.id);
        } else {
            assert!(!c.pass && !c.failed(), "{}", c.id);
        }
    }
    let _ = std::fs::remove_dir_all(single);
    let _ = std::fs::remove_dir_all(ens);
}
