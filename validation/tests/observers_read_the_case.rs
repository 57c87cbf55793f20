//! An observer reads the geometry it judges by from the case it judges, never a copy of it: a
//! `--set` that moves the wet dam break's reservoir moves the Stoker solution it is judged
//! against.

use validation::cases::{self, Profile};
use validation::results::Series;

fn stoker(sets: &[(&str, &str)]) -> serde_json::Value {
    let reg = cases::find("dam-break-wet").expect("registered");
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let loaded = reg.load(Profile::Quick, &sets).expect("loads");
    let observer = reg.observe(&loaded).expect("observer");
    observer.extra(&Series::default())["stoker"].clone()
}

#[test]
fn the_dam_break_reference_follows_a_set_on_the_reservoir() {
    let file = stoker(&[]);
    assert_eq!(file["h0"], 0.15);
    assert_eq!(file["h1"], 0.038);
    assert_eq!(file["gate"], 0.38);
    let moved = stoker(&[
        ("blocks[0].shape.max", "[0.5, 0.2]"),
        ("initial.hydrostatic.surface", "0.2"),
        ("blocks[1].shape.min[0]", "0.5"),
    ]);
    assert_eq!(moved["h0"], 0.2);
    assert_eq!(moved["gate"], 0.5);
    let speed = |s: &serde_json::Value| s["bore_speed"].as_f64().unwrap();
    assert!(
        speed(&moved) > speed(&file),
        "a deeper reservoir sends a faster bore"
    );
}
