//! `ndbg validate` replays a plan from the whole assembly: plans that are not a
//! disassembly of this product, or whose motions collide, fail with the step and why.

mod common;

use common::*;
use serde_json::{json, Value};

fn pen() -> String {
    repo("urdf/pen.urdf").to_str().unwrap().to_string()
}

/// The pen's plan (button, ink, spring, clip, tail off the body).
fn pen_plan() -> Value {
    let (code, out, err) = ndbg(&["plan", &pen(), "--json", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let plan: Value = serde_json::from_str(&out).unwrap();
    let moving: Vec<&str> = plan["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["moving"][0].as_str().unwrap())
        .collect();
    assert_eq!(moving, ["button", "ink", "spring", "clip", "tail"]);
    plan
}

/// Validates `plan` against the pen: exit code and stdout.
fn validate(plan: &Value, tag: &str) -> (i32, String) {
    let file =
        std::env::temp_dir().join(format!("ndbg-validate-{}-{tag}.json", std::process::id()));
    std::fs::write(&file, plan.to_string()).unwrap();
    let (code, out, err) = ndbg(&["validate", &pen(), file.to_str().unwrap()]);
    (code, out + &err)
}

#[test]
fn a_clean_plan_replays_clean() {
    let (code, out) = validate(&pen_plan(), "clean");
    assert_eq!(code, 0, "{out}");
    assert!(
        out.contains("5 steps replayed from the whole assembly"),
        "{out}"
    );
}

#[test]
fn a_reversed_plan_fails_at_its_first_step() {
    let mut plan = pen_plan();
    plan["steps"].as_array_mut().unwrap().reverse();
    let (code, out) = validate(&plan, "reversed");
    assert_eq!(code, 2, "{out}");
    assert!(
        out.contains("step 1: 'from' is not a current subassembly"),
        "{out}"
    );
}

#[test]
fn the_tail_cannot_leave_while_the_clip_holds_it() {
    let mut plan = pen_plan();
    let steps = plan["steps"].as_array_mut().unwrap();
    let (clip, tail) = (steps[3].clone(), steps[4].clone());
    // The tail leaves {tail, body, clip} along its own direction, then the clip.
    steps[3] = json!({"from": ["tail", "body", "clip"], "moving": ["tail"],
                      "direction": tail["direction"], "cell": "face"});
    steps[4] = json!({"from": ["body", "clip"], "moving": ["clip"],
                      "direction": clip["direction"], "cell": "vertex"});
    let (code, out) = validate(&plan, "tail");
    assert_eq!(code, 2, "{out}");
    assert!(out.contains("step 4: 'tail' penetrates 'clip'"), "{out}");
    // The same motion without the earlier steps' context: the 'from' it names is not
    // current when the clip step is dropped.
    let mut plan = pen_plan();
    plan["steps"].as_array_mut().unwrap().remove(3);
    let (code, out) = validate(&plan, "noclip");
    assert_eq!(code, 2, "{out}");
    assert!(
        out.contains("step 4: 'from' is not a current subassembly"),
        "{out}"
    );
}

#[test]
fn plans_that_are_no_disassembly_of_this_product_fail() {
    // A part removed twice.
    let mut plan = pen_plan();
    let first = plan["steps"][0].clone();
    plan["steps"].as_array_mut().unwrap().insert(1, first);
    let (code, out) = validate(&plan, "twice");
    assert_eq!(code, 2, "{out}");
    assert!(
        out.contains("step 2: 'from' is not a current subassembly"),
        "{out}"
    );
    // Truncated, and empty: parts left together, neither split nor stuck.
    for keep in [2, 0] {
        let mut plan = pen_plan();
        plan["steps"].as_array_mut().unwrap().truncate(keep);
        let (code, out) = validate(&plan, &format!("truncated{keep}"));
        assert_eq!(code, 2, "{out}");
        assert!(out.contains("neither split nor listed as stuck"), "{out}");
    }
    // Another product's parts.
    let mut plan = pen_plan();
    plan["parts"] = json!(["base", "plate1"]);
    let (code, out) = validate(&plan, "foreign");
    assert_eq!(code, 2, "{out}");
    assert!(out.contains("its parts are not the assembly's"), "{out}");
    // A step naming a part twice, or one the product lacks.
    let mut plan = pen_plan();
    plan["steps"][0]["moving"] = json!(["button", "button"]);
    let (code, out) = validate(&plan, "dup");
    assert_eq!(code, 2, "{out}");
    assert!(out.contains("step 1: names part 'button' twice"), "{out}");
}

#[test]
fn directions_must_be_finite_and_non_zero_and_are_checked_as_given() {
    let mut plan = pen_plan();
    plan["steps"][0]["direction"] = json!([0.0, 0.0, 0.0]);
    let (code, out) = validate(&plan, "zero");
    assert_eq!(code, 2, "{out}");
    assert!(
        out.contains("step 1: direction [0, 0, 0] is not a finite non-zero vector"),
        "{out}"
    );
    // Huge components do not overflow into a direction that checks nothing: the
    // button pushed diagonally into the body collides.
    let mut plan = pen_plan();
    plan["steps"][0]["direction"] = json!([1e308, 1e308, 1e308]);
    let (code, out) = validate(&plan, "huge");
    assert_eq!(code, 2, "{out}");
    assert!(out.contains("step 1: 'button' penetrates"), "{out}");
}

#[test]
fn a_file_that_is_no_plan_is_an_input_error() {
    let file = std::env::temp_dir().join(format!("ndbg-validate-{}-bad.json", std::process::id()));
    std::fs::write(&file, "{\"steps\": 3}").unwrap();
    let (code, _, err) = ndbg(&["validate", &pen(), file.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("not a plan"), "{err}");
}
