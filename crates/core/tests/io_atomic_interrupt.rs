//! An atomic write that a stop signal interrupts keeps the old file and leaves no temporary.
//! Alone in its test binary: `remove_unfinished` stops every write in the process.

use std::io;

use cagefree_core::io::{remove_unfinished, write_atomically};

#[test]
fn a_write_stopped_by_remove_unfinished_leaves_the_old_file_and_no_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("alpha.npy");
    std::fs::write(&path, "old").unwrap();
    let result = write_atomically::<io::Error>(&path, |out| {
        out.write_all(b"new, half")?;
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 2, "the temporary is there while writing");
        // What the signal thread does, except that it then holds the lock until exit.
        drop(remove_unfinished());
        Ok(())
    });
    assert_eq!(
        result.unwrap_err().kind(),
        io::ErrorKind::Interrupted,
        "the write must not rename its temporary into place"
    );
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|entry| entry.unwrap().file_name())
        .collect();
    assert_eq!(names, ["alpha.npy"]);
}
