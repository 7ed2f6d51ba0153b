//! `-o` as a hostile tester uses it (issue 17): interrupted writes, links,
//! devices and full disks. Every test runs the real binary.

mod common;

use std::fs;
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use common::{Scratch, assert_mentions, assert_success, framereg, p, stderr};

/// The marker of framereg's temporary file names (`.NAME.framereg-tmp.PID.N`).
const MARKER: &str = ".framereg-tmp.";

/// Stations in the large inputs: the output is about 8 MB, so writing and
/// syncing it takes long enough to be interrupted.
const STATIONS: usize = 200_000;

const OLD: &str = "the previous content\n";

/// Writes large pose and point files for `framereg pairs`.
fn large_inputs(scratch: &Scratch) {
    let mut poses = String::with_capacity(STATIONS * 40);
    let mut points = String::with_capacity(STATIONS * 25);
    for i in 0..STATIONS {
        poses.push_str(&format!("{i}.5,{}.25,3.125,0.1,0.2,0.3\n", i % 7));
        points.push_str(&format!("{i}.5,{}.25,3.125\n", i % 7));
    }
    fs::write(scratch.path("poses.csv"), poses).unwrap();
    fs::write(scratch.path("points.csv"), points).unwrap();
}

fn spawn_pairs(scratch: &Scratch, output: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_framereg"))
        .args(["pairs", "--convention", "ur", "--robot"])
        .arg(scratch.path("poses.csv"))
        .arg("--world")
        .arg(scratch.path("points.csv"))
        .arg("-o")
        .arg(output)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

fn temporaries(scratch: &Scratch) -> Vec<String> {
    scratch
        .files()
        .into_iter()
        .filter(|name| name.contains(MARKER))
        .collect()
}

/// Polls until a temporary file exists (the process is between creating it and
/// renaming it) and returns true, or returns false when the process finished
/// first.
fn wait_for_temporary(scratch: &Scratch, child: &mut Child) -> bool {
    let deadline = Instant::now() + Duration::from_secs(120);
    while Instant::now() < deadline {
        if !temporaries(scratch).is_empty() {
            return true;
        }
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    panic!("framereg pairs neither wrote a temporary file nor finished in 120 s");
}

#[cfg(unix)]
fn terminate(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success(), "kill {signal} failed");
}

#[cfg(unix)]
fn signal_of(status: ExitStatus) -> Option<i32> {
    use std::os::unix::process::ExitStatusExt;
    status.signal()
}

/// Interrupts `framereg pairs` mid-write with `signal` (a `kill` option) until
/// one attempt lands between the temporary file's creation and its rename, and
/// returns the scratch directory and the process's exit status then. Attempts
/// where the process finished first, or the signal came after the rename, must
/// still leave the old or the whole new file.
#[cfg(unix)]
fn interrupt_mid_write(suite_name: &str, signal: &str) -> (Scratch, ExitStatus) {
    let scratch = Scratch::new("output", suite_name);
    large_inputs(&scratch);
    let output = scratch.path("pairs.csv");
    for _attempt in 0..5 {
        fs::write(&output, OLD).unwrap();
        let mut child = spawn_pairs(&scratch, &output);
        let caught = wait_for_temporary(&scratch, &mut child);
        if caught {
            terminate(&child, signal);
        }
        let status = child.wait().unwrap();
        let content = fs::read_to_string(&output).unwrap();
        if caught && content == OLD {
            return (scratch, status);
        }
        // Too late: the rename had happened, so the file must be complete.
        assert!(
            content.starts_with("src_x,"),
            "damaged output: {:.80}",
            content
        );
        assert_eq!(content.lines().count(), STATIONS + 1);
        assert!(temporaries(&scratch).is_empty(), "{:?}", scratch.files());
    }
    panic!("five attempts never interrupted the write between create and rename");
}

#[cfg(unix)]
#[test]
fn sigterm_mid_write_keeps_the_old_file_and_removes_the_temporary() {
    let (scratch, status) = interrupt_mid_write("sigterm", "-TERM");
    assert_eq!(signal_of(status), Some(15), "{status:?}");
    assert_eq!(fs::read_to_string(scratch.path("pairs.csv")).unwrap(), OLD);
    assert!(temporaries(&scratch).is_empty(), "{:?}", scratch.files());
}

#[cfg(unix)]
#[test]
fn sigint_mid_write_keeps_the_old_file_and_removes_the_temporary() {
    let (scratch, status) = interrupt_mid_write("sigint", "-INT");
    assert_eq!(signal_of(status), Some(2), "{status:?}");
    assert_eq!(fs::read_to_string(scratch.path("pairs.csv")).unwrap(), OLD);
    assert!(temporaries(&scratch).is_empty(), "{:?}", scratch.files());
}

/// SIGKILL cannot be handled: the old file is intact and the leftover, if any,
/// carries the recognisable name (documented as safe to delete).
#[cfg(unix)]
#[test]
fn sigkill_mid_write_keeps_the_old_file() {
    let (scratch, status) = interrupt_mid_write("sigkill", "-KILL");
    assert_eq!(signal_of(status), Some(9), "{status:?}");
    assert_eq!(fs::read_to_string(scratch.path("pairs.csv")).unwrap(), OLD);
    for name in scratch.files() {
        assert!(
            ["pairs.csv", "poses.csv", "points.csv"].contains(&name.as_str())
                || name.starts_with(".pairs.csv.framereg-tmp."),
            "unexpected file {name}"
        );
    }
}

fn small_inputs(scratch: &Scratch) {
    scratch.write("poses.csv", "0,0,0,0,0,0\n1,0,0,0,0,0\n0,1,0,0,0,0\n");
    scratch.write("points.csv", "5,0,0\n6,0,0\n5,1,0\n");
}

fn pairs_to(scratch: &Scratch, output: &Path) -> std::process::Output {
    framereg(&[
        "pairs",
        "--convention",
        "ur",
        "--robot",
        p(&scratch.path("poses.csv")),
        "--world",
        p(&scratch.path("points.csv")),
        "-o",
        p(output),
    ])
}

#[cfg(target_os = "linux")]
#[test]
fn dev_full_fails_with_no_space() {
    let scratch = Scratch::new("output", "devfull");
    small_inputs(&scratch);
    let out = pairs_to(&scratch, Path::new("/dev/full"));
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_mentions(&stderr(&out), &["/dev/full", "No space left on device"]);
}

#[cfg(target_os = "linux")]
#[test]
fn dev_null_stays_a_device_and_the_write_succeeds() {
    use std::os::unix::fs::FileTypeExt;
    let scratch = Scratch::new("output", "devnull");
    small_inputs(&scratch);
    let out = pairs_to(&scratch, Path::new("/dev/null"));
    assert_success(&out);
    assert!(
        fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
}

/// A private device node made with mknod (root only): it must stay a device
/// node, not be replaced by a regular file.
#[cfg(target_os = "linux")]
#[test]
fn a_private_device_node_stays_a_device_node() {
    use std::os::unix::fs::FileTypeExt;
    let scratch = Scratch::new("output", "mknod");
    small_inputs(&scratch);
    let node = scratch.path("null-device");
    // 1,3 is the null device.
    let made = Command::new("mknod")
        .arg(&node)
        .args(["c", "1", "3"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|status| status.success());
    if !made {
        println!("SKIPPED a_private_device_node_stays_a_device_node: mknod needs root");
        return;
    }
    let out = pairs_to(&scratch, &node);
    assert_success(&out);
    assert!(fs::metadata(&node).unwrap().file_type().is_char_device());
    assert!(temporaries(&scratch).is_empty(), "{:?}", scratch.files());
}

/// A FIFO is written in place: a reader on the other end gets the CSV.
#[cfg(target_os = "linux")]
#[test]
fn a_fifo_is_written_in_place() {
    use std::os::unix::fs::FileTypeExt;
    let scratch = Scratch::new("output", "fifo");
    small_inputs(&scratch);
    let fifo = scratch.path("pipe");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::read_to_string(fifo).unwrap())
    };
    let out = pairs_to(&scratch, &fifo);
    assert_success(&out);
    let text = reader.join().unwrap();
    assert!(
        text.starts_with("src_x,src_y,src_z,dst_x,dst_y,dst_z\n"),
        "{text}"
    );
    assert_eq!(text.lines().count(), 4);
    assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

#[cfg(unix)]
#[test]
fn a_symlink_output_replaces_its_target_and_stays_a_link() {
    let scratch = Scratch::new("output", "symlink");
    small_inputs(&scratch);
    let target = scratch.write("real.csv", OLD);
    let link = scratch.path("link.csv");
    std::os::unix::fs::symlink("real.csv", &link).unwrap();
    let out = pairs_to(&scratch, &link);
    assert_success(&out);
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let text = fs::read_to_string(&target).unwrap();
    assert!(text.starts_with("src_x,"), "{text}");
    assert!(temporaries(&scratch).is_empty(), "{:?}", scratch.files());
}

/// `-o /dev/stdout` into a pipe (the test's capture) writes the CSV there.
#[cfg(target_os = "linux")]
#[test]
fn dev_stdout_into_a_pipe_gets_the_output() {
    let scratch = Scratch::new("output", "stdout-pipe");
    small_inputs(&scratch);
    let out = pairs_to(&scratch, Path::new("/dev/stdout"));
    assert_success(&out);
    let text = common::stdout(&out);
    assert!(
        text.starts_with("src_x,src_y,src_z,dst_x,dst_y,dst_z\n"),
        "{text}"
    );
}

/// `-o /dev/stdout` with standard output redirected to a file (`>>` keeps what
/// the file held): the file is written in place, not replaced beside it.
#[cfg(target_os = "linux")]
#[test]
fn dev_stdout_redirected_to_a_file_appends_into_it() {
    use std::os::unix::fs::MetadataExt;
    let scratch = Scratch::new("output", "stdout-file");
    small_inputs(&scratch);
    let captured = scratch.write("captured.txt", OLD);
    let inode = fs::metadata(&captured).unwrap().ino();
    let file = fs::OpenOptions::new().append(true).open(&captured).unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_framereg"))
        .args(["pairs", "--convention", "ur", "--robot"])
        .arg(scratch.path("poses.csv"))
        .arg("--world")
        .arg(scratch.path("points.csv"))
        .args(["-o", "/dev/stdout"])
        .stdout(Stdio::from(file))
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let text = fs::read_to_string(&captured).unwrap();
    assert!(text.starts_with(OLD), "{text}");
    assert!(
        text.contains("src_x,src_y,src_z,dst_x,dst_y,dst_z\n"),
        "{text}"
    );
    assert_eq!(fs::metadata(&captured).unwrap().ino(), inode);
    assert!(temporaries(&scratch).is_empty(), "{:?}", scratch.files());
}
