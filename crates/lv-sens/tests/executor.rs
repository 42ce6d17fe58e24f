//! The executor: same bytes whatever the thread count; failing cases are rows, not aborts.

use lv_core::dynamics::Dof;
use lv_core::mission::MissionDocument;
use lv_core::params::Parameter;
use lv_sens::cases::{linspace, oat_cases};
use lv_sens::record::{sweep_row, InsertionRecord};
use lv_sens::table::row_line;
use lv_sens::{run_cases, CaseRecord, ExecutorOptions, Hooks};

fn sweep_csv(sweeps: &[(Parameter, Vec<f64>)], threads: usize) -> (String, Vec<CaseRecord>) {
    let doc = MissionDocument::default_mission().unwrap();
    let cases = oat_cases(sweeps);
    let mut csv = String::new();
    let mut nominal: Option<InsertionRecord> = None;
    let mut records = Vec::new();
    run_cases(
        &doc,
        &cases,
        0,
        ExecutorOptions {
            dof: Dof::Three,
            threads,
        },
        Hooks::default(),
        |r| {
            if r.index == 0 {
                nominal = r.insertion;
            }
            csv.push_str(&row_line(&sweep_row(r, nominal.as_ref(), 0)).unwrap());
            csv.push('\n');
            records.push(r.clone());
            Ok(())
        },
    )
    .unwrap();
    (csv, records)
}

#[test]
fn one_two_and_four_threads_give_byte_identical_csv() {
    let sweeps = vec![
        (
            Parameter::parse("stage2_isp").unwrap(),
            linspace(-4.0, 4.0, 5),
        ),
        (
            Parameter::parse("stage4_ignition").unwrap(),
            linspace(-10.0, 10.0, 4),
        ),
        (
            Parameter::parse("vehicle.payload.mass_kg").unwrap(),
            vec![-50.0, 25.0],
        ),
    ];
    let (one, records) = sweep_csv(&sweeps, 1);
    assert_eq!(records.len(), 12);
    assert!(records.iter().all(|r| r.insertion.is_some()), "{one}");
    for threads in [2, 4] {
        let (other, _) = sweep_csv(&sweeps, threads);
        assert_eq!(one, other, "{threads} threads");
    }
}

#[test]
fn failing_cases_in_the_middle_leave_every_other_row_intact() {
    // Pitch-over end shifted by -20 s ends before it starts: invalid; +0.5 and -0.5 are fine.
    let sweeps = vec![(
        Parameter::parse("pitchover_end").unwrap(),
        vec![-0.5, -20.0, 0.5],
    )];
    let (csv, records) = sweep_csv(&sweeps, 2);
    assert_eq!(records.len(), 4, "{csv}");
    assert_eq!(records[2].status, lv_sens::record::CaseStatus::Invalid);
    assert!(
        records[2].reason.contains("flight.pitchover.end_s"),
        "{}",
        records[2].reason
    );
    for i in [0, 1, 3] {
        assert_eq!(
            records[i].status,
            lv_sens::record::CaseStatus::Orbit,
            "{csv}"
        );
        assert!(records[i].insertion.is_some());
    }
    // Neighbours are exactly what they are when run alone.
    let (alone, _) = sweep_csv(
        &[(Parameter::parse("pitchover_end").unwrap(), vec![0.5])],
        1,
    );
    let last_alone = alone.lines().nth(1).unwrap();
    let last_mixed = csv.lines().nth(3).unwrap();
    assert_eq!(
        last_alone.split_once(',').unwrap().1,
        last_mixed.split_once(',').unwrap().1
    );
}
