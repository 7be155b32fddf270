//! The recording importers on the real NinaPro DB1 sessions and the West & Hogan MATLAB
//! exports kept beside the repository (never copied into it); each test prints "skipped: …"
//! when they are absent.
mod common;

use handseg::glove::import::{import_recording, import_recording_with, ImportOptions};
use handseg::io::graspdb14::parse_trial;
use handseg::io::recording::SourceFormat;

use common::shared;

#[test]
fn ninapro_sessions_open_as_one_labelled_trial_at_100_hz() {
    let Some(dir) = shared("ninapro-db1/raw") else { return };
    for s in 1..=3 {
        let name = format!("S{s}_A1_E1.mat");
        let bytes = std::fs::read(dir.join(&name)).unwrap();
        let r = import_recording(&name, &bytes, &ImportOptions::default()).unwrap();
        assert_eq!(r.trials.len(), 1);
        let t = &r.trials[0];
        assert_eq!(t.format, SourceFormat::Ninapro);
        assert!(t.trial.n_frames() > 90_000, "{name}: {}", t.trial.n_frames());
        assert!((t.trial.rate_hz - 100.0).abs() < 1e-6, "{name}: {}", t.trial.rate_hz);
        let a = t.annotation.as_ref().unwrap();
        // 12 movements × 10 repetitions, rests around each.
        let moves = a.intervals.iter().filter(|i| i.label.starts_with("move-")).count();
        assert!((110..=130).contains(&moves), "{name}: {moves} movement intervals");
        assert_eq!(a.intervals.first().unwrap().start_frame, 0);
        assert_eq!(a.intervals.last().unwrap().end_frame, t.trial.n_frames());
        assert!(a.intervals.iter().any(|i| i.label == "move-thumb-extension-r10"), "{name}");
        let split = import_recording(&name, &bytes, &ImportOptions { split_repetitions: true, ..ImportOptions::default() }).unwrap();
        assert_eq!(split.trials.len(), moves, "{name}");
        assert!(split.trials.iter().all(|t| t.annotation.as_ref().unwrap().intervals.iter().filter(|i| i.label.starts_with("move-")).count() == 1));
    }
}

/// The shipped 60 Hz trials were converted from these sessions with the same calibration:
/// every third 60 Hz frame falls on a native frame, and there they agree to rounding.
#[test]
fn the_ninapro_calibration_reproduces_the_shipped_trials() {
    let (Some(raw), Some(trials)) = (shared("ninapro-db1/raw"), shared("ninapro-db1/trials")) else { return };
    let manifest = std::fs::read_to_string(trials.join("manifest.csv")).unwrap();
    let mut sessions = std::collections::HashMap::new();
    let mut compared = 0;
    for row in manifest.lines().skip(1) {
        let f: Vec<&str> = row.split(',').collect();
        let (file, subject, native_start) = (f[0], f[1], f[9].parse::<usize>().unwrap());
        let name = format!("S{subject}_A1_E1.mat");
        if !raw.join(&name).is_file() {
            continue;
        }
        let session = sessions.entry(name.clone()).or_insert_with(|| {
            let bytes = std::fs::read(raw.join(&name)).unwrap();
            import_recording(&name, &bytes, &ImportOptions::default()).unwrap().trials.remove(0).trial
        });
        let shipped = parse_trial(file, &std::fs::read_to_string(trials.join(file)).unwrap()).unwrap();
        for i in (0..shipped.n_frames()).step_by(3) {
            let ours = session.frame(native_start + i * 100 / 60);
            for (c, (a, b)) in ours.iter().zip(shipped.frame(i)).enumerate() {
                assert!((a - b).abs() < 2e-5, "{file} frame {i} sensor {c}: {a} vs {b}");
            }
            compared += 1;
        }
    }
    assert!(compared > 1000, "{compared} frames compared");
}

#[test]
fn the_west_export_opens_as_35_trials_at_their_own_rates() {
    let Some(dir) = shared("west-r2g/raw") else { return };
    let x = std::fs::read(dir.join("X_R2G_SUBJECTbyOBJECT_raw.mat")).unwrap();
    let t = std::fs::read(dir.join("t_R2G_SUBJECTbyOBJECT_raw.mat")).unwrap();
    let name = "X_R2G_SUBJECTbyOBJECT_raw.mat";
    // Alone it has no times: the error says to pick them or give a rate.
    let e = import_recording(name, &x, &ImportOptions::default()).unwrap_err().to_string();
    assert!(e.contains("pick the time variable or give the rate"), "{e}");
    let r = import_recording_with(name, &x, &[("t_R2G_SUBJECTbyOBJECT_raw.mat", &t)], &ImportOptions::default()).unwrap();
    assert_eq!(r.trials.len(), 35);
    assert_eq!(r.trials[0].trial.name, "X_R2G_SUBJECTbyOBJECT_raw.mat{1,1}");
    let frames: usize = r.trials.iter().map(|t| t.trial.n_frames()).sum();
    assert_eq!(frames, 165_174);
    let rates: Vec<f64> = r.trials.iter().map(|t| t.trial.rate_hz).collect();
    assert!(rates.iter().all(|&h| (30.0..180.0).contains(&h)), "{rates:?}");
    assert!(rates.iter().any(|&h| h < 40.0) && rates.iter().any(|&h| h > 160.0), "{rates:?}");
    // Four takes back to back, each restarting its clock.
    assert!(r.trials.iter().all(|t| t.clock_restarts >= 3), "{:?}", r.trials.iter().map(|t| t.clock_restarts).collect::<Vec<_>>());
    assert!(r.trials.iter().all(|t| t.trial.time_s.windows(2).all(|w| w[1] >= w[0])));
}

#[test]
fn the_command_line_reads_both() {
    let Some(np) = shared("ninapro-db1/raw") else { return };
    let s1 = np.join("S1_A1_E1.mat").to_string_lossy().into_owned();
    let (ok, out, err) = common::handseg(&["info", "--json", &s1]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v[0]["frames"], 101_014);
    assert_eq!(v[0]["rate_hz"], 100.0);
    assert_eq!(v[0]["format"], "NinaPro MAT");
    assert_eq!(v[0]["annotation"]["intervals"][1]["label"], "move-index-flexion-r01");
    assert_eq!(v[0]["calibration"]["gain_rad_per_count"][4], -0.0155);
    let Some(west) = shared("west-r2g/raw") else { return };
    let x = west.join("X_R2G_SUBJECTbyOBJECT_raw.mat").to_string_lossy().into_owned();
    let (ok, out, err) = common::handseg(&["info", "--json", &x]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 35);
    let (ok, out, err) = common::handseg(&["segment", "--json", "--cell", "4,2", &x]);
    assert!(ok, "{err}");
    assert!(out.contains("\"segments\""), "{out}");
    let (ok, _, err) = common::handseg(&["segment", &x]);
    assert!(!ok && err.contains("holds 35 trials") && err.contains("--cell"), "{err}");
}
