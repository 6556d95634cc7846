//! One case of `report elastic` (physics.md §8), printed: for trying a resolution or a time
//! step without running the whole report.
//!
//! `cargo run --release --no-default-features --example elastic_case -- CASE N [SAFETY] [wall]` with
//! CASE one of `clamped`, `simple` (circular plates), `bar`, `sphere` (rigid caps),
//! `platens` (sphere between platens), `graded` (the graded bar: N and SAFETY ignored but for
//! SAFETY, its explicit runs' time step); N elements through the thickness (across the bar);
//! SAFETY: damped relaxation (the bar: the explicit run) at that time-step safety factor
//! instead of the static solver (`-` for the static solver); `wall`: the wall calibration.
use shellcrack::scene::schema::CalibrationSpecimen;
use shellcrack::studies::report::elastic::{
    Method, Support, bar_case, graded_bar_case, plate_case, sphere_case, sphere_platens_case,
};
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let case = args.first().map_or("clamped", String::as_str);
    let n = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2.0);
    let safety: Option<f64> = args.get(2).and_then(|s| s.parse().ok());
    let method = safety.map_or(Method::Static, Method::Relax);
    let c = if args.get(3).map(String::as_str) == Some("wall") {
        CalibrationSpecimen::Wall
    } else {
        CalibrationSpecimen::Bulk
    };
    let one = |r: shellcrack::error::Result<_>| r.map(|r| vec![r]);
    let r = match case {
        "clamped" => one(plate_case(Support::Clamped, n, c, method, 1)),
        "simple" => one(plate_case(Support::SimplySupported, n, c, method, 1)),
        "bar" => one(bar_case(n, safety.unwrap_or(0.3), 1)),
        "sphere" => one(sphere_case(n, c, method, 1)),
        "platens" => one(sphere_platens_case(n, c, method, 1)),
        "graded" => graded_bar_case(safety.unwrap_or(0.3), 1),
        other => Err(shellcrack::Error::Input(format!(
            "unknown case {other}: clamped, simple, bar, sphere, platens or graded"
        ))),
    };
    match r {
        Ok(r) => println!("{r:#?}"),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
