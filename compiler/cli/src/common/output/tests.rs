//! The rules of `output`, on real files in a temporary directory.

use std::fs;
use std::os::unix::fs::{MetadataExt, PermissionsExt, symlink};
use std::path::Path;
use std::process::Command;

use super::Outputs;

fn write_one(path: &Path, bytes: &[u8]) -> Result<(), String> {
    Outputs::reading::<&Path>(&[]).plan(path)?.write(bytes)
}

fn mode(path: &Path) -> u32 {
    fs::metadata(path).unwrap().permissions().mode() & 0o7777
}

#[test]
fn replaces_existing_content_and_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.txt");
    fs::write(&path, "old").unwrap();
    write_one(&path, b"new").unwrap();
    assert_eq!(fs::read_to_string(&path).unwrap(), "new");
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn a_missing_directory_is_refused_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("missing-dir").join("a.txt");
    let e = Outputs::reading::<&Path>(&[]).plan(&path).unwrap_err();
    assert!(e.contains("cannot write"), "{e}");
    assert!(!path.exists());
}

#[test]
fn writes_through_a_symlink_to_its_target() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("sub").join("real.txt");
    fs::create_dir(dir.path().join("sub")).unwrap();
    fs::write(&real, "old").unwrap();
    let link = dir.path().join("link.txt");
    symlink("sub/real.txt", &link).unwrap();
    write_one(&link, b"new").unwrap();
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(fs::read_to_string(&real).unwrap(), "new");
    assert_eq!(fs::read_dir(dir.path().join("sub")).unwrap().count(), 1);
}

#[test]
fn a_dangling_symlink_creates_its_target() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("link.txt");
    symlink("made.txt", &link).unwrap();
    write_one(&link, b"new").unwrap();
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(
        fs::read_to_string(dir.path().join("made.txt")).unwrap(),
        "new"
    );
}

#[test]
fn keeps_hard_links_together() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.txt");
    let b = dir.path().join("b.txt");
    fs::write(&a, "old").unwrap();
    fs::hard_link(&a, &b).unwrap();
    write_one(&a, b"new").unwrap();
    assert_eq!(fs::read_to_string(&b).unwrap(), "new");
    assert_eq!(fs::metadata(&a).unwrap().nlink(), 2);
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn refuses_a_fifo_a_device_and_a_directory() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let e = write_one(&fifo, b"x").unwrap_err();
    assert!(e.contains("a FIFO, not a regular file"), "{e}");
    let e = write_one(Path::new("/dev/null"), b"x").unwrap_err();
    assert!(e.contains("a character device"), "{e}");
    let e = write_one(dir.path(), b"x").unwrap_err();
    assert!(e.contains("a directory"), "{e}");
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
}

use std::os::unix::fs::FileTypeExt;

#[test]
fn a_new_file_gets_the_umask_and_a_replaced_file_keeps_its_mode() {
    let dir = tempfile::tempdir().unwrap();
    // What this process's umask makes of 0666, as std's own create does it.
    let reference = dir.path().join("reference");
    fs::File::create(&reference).unwrap();
    let new = dir.path().join("new.txt");
    write_one(&new, b"x").unwrap();
    assert_eq!(mode(&new), mode(&reference));
    let kept = dir.path().join("kept.txt");
    fs::write(&kept, "old").unwrap();
    fs::set_permissions(&kept, fs::Permissions::from_mode(0o640)).unwrap();
    write_one(&kept, b"new").unwrap();
    assert_eq!(mode(&kept), 0o640);
    fs::set_permissions(&kept, fs::Permissions::from_mode(0o644)).unwrap();
    write_one(&kept, b"newer").unwrap();
    assert_eq!(mode(&kept), 0o644);
}

#[test]
fn a_read_only_file_stays_unwritten() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ro.txt");
    fs::write(&path, "old").unwrap();
    fs::set_permissions(&path, fs::Permissions::from_mode(0o444)).unwrap();
    let e = write_one(&path, b"new").unwrap_err();
    assert!(e.contains("read-only"), "{e}");
    assert_eq!(fs::read_to_string(&path).unwrap(), "old");
}

#[test]
fn an_input_is_found_whatever_its_spelling() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("x.fcl");
    fs::write(&input, "old").unwrap();
    let link = dir.path().join("link.fcl");
    symlink("x.fcl", &link).unwrap();
    let hard = dir.path().join("hard.fcl");
    fs::hard_link(&input, &hard).unwrap();
    let dotted = dir.path().join(".").join("x.fcl");
    for spelling in [&input, &link, &hard, &dotted] {
        let e = Outputs::reading(&[&input]).plan(spelling).unwrap_err();
        assert!(e.contains("it is the input"), "{}: {e}", spelling.display());
    }
    assert!(Outputs::reading(&[&input]).plan_in_place(&link).is_ok());
}

#[test]
fn two_outputs_may_not_be_one_file_even_before_it_exists() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("r.json");
    let b = dir.path().join("sub").join("..").join("r.json");
    fs::create_dir(dir.path().join("sub")).unwrap();
    let mut outputs = Outputs::reading::<&Path>(&[]);
    outputs.plan(&a).unwrap();
    let e = outputs.plan(&b).unwrap_err();
    assert!(e.contains("twice"), "{e}");
}
