//! The VM's initramfs: busybox, the CAN modules, `/init` (vm/init.sh), the
//! list of tests to run, the static binaries at their host paths (tests
//! spawn them through `env!("CARGO_BIN_EXE_…")`), and the workspace's
//! source files at theirs (tests may read e.g. `models/can.toml`).
use crate::assets::{MODULES, VmAssets};
use crate::cpio;
use crate::static_build::StaticBuild;
use crate::workspace::Workspace;
use anyhow::{Context, Result};
use std::collections::BTreeSet;
use std::fs::{self, File};
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::process::Command;

const INIT: &str = include_str!("../vm/init.sh");

/// Source files larger than this stay out of the VM (none are expected;
/// it keeps an accidental data file from bloating the VM's memory).
const MAX_SOURCE_FILE: u64 = 16 << 20;

/// What goes into the VM besides the fixed parts.
pub struct Contents<'a> {
    pub build: &'a StaticBuild,
    pub iface: &'a str,
    /// Extra arguments for every vcan test binary.
    pub test_args: &'a [String],
}

/// Writes the initramfs to `out` and returns its size in bytes.
pub fn write(out: &Path, ws: &Workspace, assets: &VmAssets, contents: &Contents) -> Result<u64> {
    // (path in the VM, file on the host, permission bits)
    let mut files: Vec<(String, PathBuf, u32)> =
        vec![("/bin/busybox".into(), assets.busybox.clone(), 0o755)];
    for (name, path) in MODULES.iter().zip(&assets.modules) {
        files.push((format!("/xtask/modules/{name}.ko"), path.clone(), 0o644));
    }
    for exe in contents
        .build
        .tests
        .iter()
        .map(|t| &t.path)
        .chain(&contents.build.bins)
    {
        files.push((utf8(exe)?.to_string(), exe.clone(), 0o755));
    }
    for source in source_files(&ws.root)? {
        files.push((utf8(&source)?.to_string(), source, 0o644));
    }
    let script = tests_script(contents);

    // Every directory, parents first (a parent sorts before its children).
    let mut dirs: BTreeSet<String> = ["/bin", "/dev", "/proc", "/sys", "/tmp", "/xtask"]
        .map(String::from)
        .into();
    for (path, _, _) in &files {
        let mut dir = Path::new(path).parent();
        while let Some(d) = dir.filter(|d| *d != Path::new("/")) {
            dirs.insert(utf8(d)?.to_string());
            dir = d.parent();
        }
    }

    let file = File::create(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut cpio = cpio::Writer::new(BufWriter::new(file));
    for dir in &dirs {
        cpio.dir(dir)?;
    }
    // Without /dev/console the kernel starts init with no output at all.
    cpio.char_dev("/dev/console", 5, 1)?;
    cpio.file("/init", 0o755, INIT.as_bytes())?;
    cpio.file("/xtask/tests.sh", 0o644, script.as_bytes())?;
    for (path, host, perm) in &files {
        let data = fs::read(host).with_context(|| format!("cannot read {}", host.display()))?;
        cpio.file(path, *perm, &data)?;
    }
    let (_, size) = cpio.finish()?;
    Ok(size)
}

/// /xtask/tests.sh: the environment of the tests and `vcan_tests`, which
/// runs each test binary one test at a time (they share the bus).
fn tests_script(contents: &Contents) -> String {
    let backtrace = std::env::var("RUST_BACKTRACE").unwrap_or_else(|_| "1".into());
    let mut script = format!(
        "# Written by `cargo xtask test` (xtask/src/image.rs).\n\
         export REQUIRE_VCAN=1 VCAN_IFACE={} RUST_BACKTRACE={}\n\
         vcan_tests() {{\n    :\n",
        quote(contents.iface),
        quote(&backtrace)
    );
    for test in &contents.build.tests {
        let dir = test.package.dir.to_string_lossy();
        let exe = test.path.to_string_lossy();
        let words = [
            &test.package.name,
            dir.as_ref(),
            exe.as_ref(),
            "--test-threads=1",
        ];
        let args = words
            .into_iter()
            .chain(contents.test_args.iter().map(String::as_str));
        let line: Vec<String> = args.map(quote).collect();
        script.push_str(&format!("    run_test {}\n", line.join(" ")));
    }
    script.push_str("}\n");
    script
}

/// A word quoted for the shell.
fn quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

/// The workspace's files as git sees them (tracked, and untracked but not
/// ignored: so no target directories), with absolute paths.
fn source_files(root: &Path) -> Result<Vec<PathBuf>> {
    let mut git = Command::new("git");
    git.arg("-C").arg(root);
    git.args([
        "ls-files",
        "-z",
        "--cached",
        "--others",
        "--exclude-standard",
    ]);
    let listing = match crate::cmd::stdout(&mut git) {
        Ok(listing) => listing,
        Err(e) => {
            eprintln!("xtask: warning: {e:#}: the VM gets no source files");
            return Ok(Vec::new());
        }
    };
    let mut files = Vec::new();
    for name in listing.split('\0').filter(|n| !n.is_empty()) {
        let path = root.join(name);
        // Deleted but still tracked files, symlinks and the like stay out.
        let Ok(meta) = fs::symlink_metadata(&path) else {
            continue;
        };
        if !meta.is_file() {
            continue;
        }
        if meta.len() > MAX_SOURCE_FILE {
            eprintln!(
                "xtask: {} is too large for the VM; left out",
                path.display()
            );
            continue;
        }
        files.push(path);
    }
    files.sort();
    files.dedup();
    Ok(files)
}

fn utf8(path: &Path) -> Result<&str> {
    path.to_str()
        .with_context(|| format!("{} is not UTF-8", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::static_build::TestExe;
    use crate::workspace::Package;

    #[test]
    fn the_test_list_runs_each_binary_in_its_package_one_test_at_a_time() {
        let package = Package {
            id: "id".into(),
            name: "canbus".into(),
            dir: "/w/crates/canbus".into(),
            bins: vec![],
            path_deps: vec![],
        };
        let build = StaticBuild {
            tests: vec![TestExe {
                package,
                path: "/w/target/deps/vcan-1".into(),
            }],
            bins: vec![],
        };
        let args = ["it's".to_string()];
        let script = tests_script(&Contents {
            build: &build,
            iface: "vcan0",
            test_args: &args,
        });
        assert!(script.contains("export REQUIRE_VCAN=1 VCAN_IFACE='vcan0'"));
        assert!(script.contains(
            "run_test 'canbus' '/w/crates/canbus' '/w/target/deps/vcan-1' '--test-threads=1' 'it'\\''s'\n"
        ));
    }
}
