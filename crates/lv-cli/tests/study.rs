//! `lvs sweep` and `lvs mc` as long runs: Monte Carlo determinism across thread counts,
//! `--resume` after an interruption, kept trajectories, bad dispersions.

mod common;

use common::{default_text, lvs_in, temp_dir};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn ok(o: &std::process::Output) {
    assert!(
        o.status.success(),
        "stdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn monte_carlo_is_the_same_bytes_on_one_two_and_four_threads() {
    let dir = temp_dir("mc-threads");
    let mut files = Vec::new();
    for threads in ["1", "2", "4"] {
        let out = format!("t{threads}");
        let o = lvs_in(
            &dir,
            &[
                "mc",
                "--samples",
                "12",
                "--seed",
                "11",
                "--dof",
                "3",
                "--threads",
                threads,
                "--out",
                &out,
            ],
        );
        ok(&o);
        files.push((
            read(&dir.join(&out).join("mc.csv")),
            read(&dir.join(&out).join("mc_summary.json")),
        ));
    }
    assert_eq!(files[0], files[1]);
    assert_eq!(files[0], files[2]);
    let csv = &files[0].0;
    // Header, the nominal (sample 0) and 12 samples; every drawn column differs from 0.
    assert_eq!(csv.lines().count(), 14, "{csv}");
    assert!(csv.lines().nth(1).unwrap().starts_with("0,orbit,0,0,"));
    let summary: serde_json::Value = serde_json::from_str(&files[0].1).unwrap();
    assert_eq!(summary["samples"], 12);
    assert_eq!(summary["seed"], 11);
    let alt = &summary["insertion"]["alt_geodetic_m"];
    assert_eq!(alt["count"], 12);
    assert!(alt["p01"].as_f64().unwrap() <= alt["mean"].as_f64().unwrap());
    assert!(alt["std"].as_f64().unwrap() > 0.0);
    assert!(summary["fraction_orbit"].as_f64().unwrap() > 0.5);
}

#[test]
fn impact_dispersions_and_their_gis_files_are_the_same_bytes_on_one_and_two_threads() {
    let dir = temp_dir("mc-impacts-threads");
    let mut files = Vec::new();
    for threads in ["1", "2"] {
        let out = format!("t{threads}");
        let args = [
            "mc",
            "--samples",
            "16",
            "--seed",
            "4",
            "--dof",
            "3",
            "--impacts",
        ];
        let mut all: Vec<&str> = args.to_vec();
        all.extend(["--threads", threads, "--out", &out]);
        ok(&lvs_in(&dir, &all));
        ok(&lvs_in(&dir, &["export", &out]));
        let names = ["mc.csv", "mc_summary.json", "lvs.geojson", "lvs.kml"];
        files.push(names.map(|n| read(&dir.join(&out).join(n))));
    }
    assert_eq!(files[0], files[1]);
    let [csv, summary, geojson, kml] = &files[0];
    let header = csv.lines().next().unwrap();
    for body in ["stage1", "stage2", "stage3", "fairing"] {
        for field in ["status", "t_s", "lat_deg", "lon_deg", "v_mps"] {
            assert!(
                header.contains(&format!("impact_{body}_{field}")),
                "{header}"
            );
        }
    }
    let summary: serde_json::Value = serde_json::from_str(summary).unwrap();
    let stage1 = &summary["impacts"]["stage1"];
    assert_eq!(stage1["impacts"], 16);
    let c97 = &stage1["ellipses"]["containment_97"];
    assert!(c97["fraction_inside"].as_f64().unwrap() >= 0.97);
    assert_eq!(c97["outline_lat_lon_deg"].as_array().unwrap().len(), 49);
    // The GeoJSON reads back with the geojson crate: each body's samples and ellipses.
    let collection: geojson::FeatureCollection = geojson.parse().unwrap();
    let kinds: Vec<String> = collection
        .features
        .iter()
        .map(|f| f.property("kind").unwrap().as_str().unwrap().to_string())
        .collect();
    assert_eq!(kinds.iter().filter(|k| *k == "mc_impacts").count(), 4);
    assert_eq!(kinds.iter().filter(|k| *k == "ellipse").count(), 16);
    assert!(kml.starts_with("<?xml") && kml.contains("<Polygon>"));
}

#[test]
fn a_longer_monte_carlo_starts_with_the_samples_of_a_shorter_one() {
    let dir = temp_dir("mc-prefix");
    for (n, out) in [("6", "short"), ("10", "long")] {
        ok(&lvs_in(
            &dir,
            &[
                "mc",
                "--samples",
                n,
                "--seed",
                "5",
                "--dof",
                "3",
                "--out",
                out,
            ],
        ));
    }
    let short = read(&dir.join("short/mc.csv"));
    let long = read(&dir.join("long/mc.csv"));
    assert!(long.starts_with(&short), "{short}\n---\n{long}");
    assert!(long.len() > short.len());
    // Another seed, other samples (the nominal row is the same).
    ok(&lvs_in(
        &dir,
        &[
            "mc",
            "--samples",
            "6",
            "--seed",
            "6",
            "--dof",
            "3",
            "--out",
            "other",
        ],
    ));
    let other = read(&dir.join("other/mc.csv"));
    assert_eq!(other.lines().nth(1), short.lines().nth(1));
    assert_ne!(other.lines().nth(2), short.lines().nth(2));
}

#[test]
fn resume_after_a_cut_at_any_byte_gives_the_uninterrupted_file() {
    let dir = temp_dir("resume-cut");
    let args = |out: &str| -> Vec<String> {
        [
            "sweep",
            "--param",
            "stage2_isp",
            "--steps",
            "7",
            "--dof",
            "3",
            "--out",
            out,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let run = |a: &[String]| lvs_in(&dir, &a.iter().map(String::as_str).collect::<Vec<_>>());
    ok(&run(&args("full")));
    let full = read(&dir.join("full/sweep.csv"));
    // Cut after the header, in the middle of a row, and just after a row's newline.
    let second_row_end = full.match_indices('\n').nth(2).unwrap().0 + 1;
    for cut in [full.find('\n').unwrap() + 1, full.len() / 2, second_row_end] {
        let out = dir.join("cut");
        let _ = std::fs::remove_dir_all(&out);
        ok(&run(&args("cut")));
        std::fs::rename(out.join("sweep.csv"), out.join("sweep.csv.partial")).unwrap();
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(out.join("sweep.csv.partial"))
            .unwrap();
        f.set_len(cut as u64).unwrap();
        let mut a = args("cut");
        a.push("--resume".into());
        let o = run(&a);
        ok(&o);
        assert!(String::from_utf8_lossy(&o.stdout).contains("resumed"));
        assert_eq!(read(&out.join("sweep.csv")), full, "cut at byte {cut}");
        assert!(!out.join("sweep.csv.partial").exists());
    }
    // A partial file of another study is refused, and left as it was.
    let mut other = args("cut");
    other[4] = "5".into();
    other.push("--resume".into());
    std::fs::write(dir.join("cut/sweep.csv.partial"), &full[..200]).unwrap();
    let o = run(&other);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("different study"));
    assert_eq!(read(&dir.join("cut/sweep.csv.partial")), full[..200]);
}

#[test]
fn resume_after_a_killed_run_gives_the_uninterrupted_file() {
    let dir = temp_dir("resume-kill");
    let args = [
        "mc",
        "--samples",
        "300",
        "--seed",
        "2",
        "--dof",
        "6",
        "--out",
    ];
    let mut child = Command::new(env!("CARGO_BIN_EXE_lvs"))
        .args(args)
        .args(["killed", "--threads", "1"])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let partial = dir.join("killed/mc.csv.partial");
    let start = Instant::now();
    // Kill once a few rows are on disk (each 6DOF case takes tens of milliseconds).
    loop {
        let rows = std::fs::read_to_string(&partial)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if rows >= 4 || start.elapsed() > Duration::from_secs(120) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(
        !status.success(),
        "the run finished before it could be killed"
    );
    assert!(!dir.join("killed/mc.csv").exists());
    let rows_at_kill = read(&partial).lines().count();
    assert!(rows_at_kill < 301, "{rows_at_kill}");

    let mut resume: Vec<&str> = args.to_vec();
    resume.extend(["killed", "--resume", "--threads", "2"]);
    let o = lvs_in(&dir, &resume);
    ok(&o);
    let mut fresh: Vec<&str> = args.to_vec();
    fresh.push("fresh");
    ok(&lvs_in(&dir, &fresh));
    assert_eq!(
        read(&dir.join("killed/mc.csv")),
        read(&dir.join("fresh/mc.csv"))
    );
    assert_eq!(
        read(&dir.join("killed/mc_summary.json")),
        read(&dir.join("fresh/mc_summary.json"))
    );
}

#[test]
fn keep_trajectories_writes_one_csv_per_flown_case() {
    let dir = temp_dir("keep");
    let o = lvs_in(
        &dir,
        &[
            "sweep",
            "--param",
            "pitchover_end",
            "--values",
            "-20,1",
            "--dof",
            "3",
            "--out",
            "s",
            "--keep-trajectories",
            "traj",
        ],
    );
    ok(&o);
    // Case 1 (pitch-over ending before it starts) is invalid: no flight, no file.
    let mut names: Vec<String> = std::fs::read_dir(dir.join("traj"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["case_000000.csv", "case_000002.csv"]);
    let t = read(&dir.join("traj/case_000002.csv"));
    assert!(t.starts_with("t_s,phase,stage,"));
    assert!(t.lines().count() > 100);
}

#[test]
fn bad_dispersions_are_reported_with_their_key_path() {
    let dir = temp_dir("bad-dispersion");
    let cases = [
        (
            "stage1_isp = { distribution = \"truncated_normal\", sigma = 0.33, min = -1.0, max = 1.0 }",
            "stage1_isp = { distribution = \"normal\", sigma = -1.0 }",
            "dispersions.stage1_isp.sigma",
        ),
        (
            "glow = { distribution = \"normal\", sigma = 5.0 }",
            "glow = { distribution = \"uniform\", min = 3.0, max = 1.0 }",
            "dispersions.glow",
        ),
        (
            "glow = { distribution = \"normal\", sigma = 5.0 }",
            "\"vehicle.stage[9].motor.isp_vac_s\" = { distribution = \"normal\", sigma = 1.0 }",
            "dispersions.\"vehicle.stage[9].motor.isp_vac_s\"",
        ),
        (
            "glow = { distribution = \"normal\", sigma = 5.0 }",
            "glow = { distribution = \"lognormal\", sigma = 5.0 }",
            "dispersions.glow",
        ),
    ];
    for (from, to, key) in cases {
        let text = default_text();
        assert!(text.contains(from), "{from}");
        std::fs::write(dir.join("bad.toml"), text.replace(from, to)).unwrap();
        let o = lvs_in(&dir, &["mc", "bad.toml", "--samples", "2", "--out", "o"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains("bad.toml") && err.contains(key),
            "{key}: {err}"
        );
        assert!(!dir.join("o/mc.csv").exists());
    }
}

#[test]
fn a_sweep_takes_several_parameters_one_at_a_time() {
    let dir = temp_dir("sweep-repeat");
    let o = lvs_in(
        &dir,
        &[
            "sweep",
            "--param",
            "stage1_isp",
            "--param",
            "glow",
            "--param",
            "stage3_thrust",
            "--values",
            "-1,1",
            "--dof",
            "3",
            "--out",
            "s",
        ],
    );
    ok(&o);
    let text = read(&dir.join("s/sweep.csv"));
    let params: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(
        params,
        [
            "nominal",
            "stage1_isp",
            "stage1_isp",
            "glow",
            "glow",
            "stage3_thrust",
            "stage3_thrust"
        ]
    );
    assert!(!text.contains(",invalid,"), "{text}");
    // A stage the vehicle does not have is bad input, named.
    let o = lvs_in(&dir, &["sweep", "--param", "stage5_isp", "--out", "t"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("vehicle.stage[4]"));
}
