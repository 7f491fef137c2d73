//! # `impact` answers each profile line as it arrives
//!
//! Goal: `flight ... | impact` over a long or endless stream gives each particle's line as soon
//! as its profile is read, not after stdin closes: the first line's answer is read back while
//! stdin is still open, then a second profile gets the second answer, then stdin closes.

mod common;
use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};

fn profile_line(diameter_m: f64) -> String {
    let case = flight::run::Case {
        diameter_m,
        ..flight::run::Case::reference(flight::run::Gas::History(
            flight::history::GasHistory::constant(12000.0, Some(4e4), 4e-4),
        ))
    };
    common::flight_line(&case)
}

#[test]
fn each_profile_line_is_answered_before_the_next_is_written() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_impact"))
        .args(["--velocity-m-s", "180", "--model", "fit", "--quiet"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let stdout = BufReader::new(child.stdout.take().unwrap());
    // the answers are read on a thread, so that a binary that waits for the end of stdin fails
    // the test by the deadline instead of hanging it
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in stdout.lines() {
            let _ = tx.send(line.unwrap());
        }
    });
    // a closed-form model answers in milliseconds: 60 s is a hung reader, not a slow machine
    let deadline = std::time::Duration::from_secs(60);
    let mut answers = vec![];
    for d in [20e-6, 30e-6] {
        writeln!(stdin, "{}", profile_line(d)).unwrap();
        stdin.flush().unwrap();
        let answer = rx
            .recv_timeout(deadline)
            .expect("no answer while stdin is open: impact waited for the end of its input");
        let v: serde_json::Value = serde_json::from_str(&answer).expect("a whole JSON line");
        answers.push(v["diameter_m"].as_f64().unwrap());
    }
    drop(stdin);
    assert!(child.wait().unwrap().success());
    assert!((answers[0] - 20e-6).abs() < 1e-9 && (answers[1] - 30e-6).abs() < 1e-9);
}
