//! What the VM is made of, from Debian's packages: QEMU (installed), and a
//! kernel with its CAN modules and a static busybox (downloaded and
//! unpacked, not installed), cached under `target/vcan-vm/`.
use crate::cmd;
use anyhow::{Context, Result, bail};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The kernel modules that give vcan, in load order (can-raw needs can,
/// vcan needs can-dev).
pub const MODULES: [&str; 4] = ["can", "can-raw", "can-dev", "vcan"];

/// The cached files the VM boots from.
#[derive(Debug)]
pub struct VmAssets {
    /// The uncompressed kernel (an ELF, booted through PVH: ~4 s under
    /// TCG), or the compressed bzImage (~9 s) if it could not be unpacked.
    pub kernel: PathBuf,
    /// `MODULES`, in that order.
    pub modules: Vec<PathBuf>,
    pub busybox: PathBuf,
}

/// Runs `apt-get update` once, before the first thing that needs the
/// package lists: a fresh CI machine has none or old ones.
#[derive(Default)]
pub struct Apt {
    updated: bool,
}

impl Apt {
    fn update_once(&mut self) -> Result<()> {
        if !self.updated && cmd::is_root() {
            eprintln!("xtask: apt-get update");
            let mut update = Command::new("apt-get");
            update.args(["-qq", "update"]).stdout(Stdio::null());
            if let Err(e) = cmd::run(&mut update) {
                eprintln!("xtask: warning: {e:#}; trying with the lists there are");
            }
        }
        self.updated = true;
        Ok(())
    }

    /// Makes sure `program` is on PATH, installing Debian's `package` when
    /// it is missing and this process is root.
    pub fn ensure_program(&mut self, program: &str, package: &str) -> Result<PathBuf> {
        if let Some(found) = cmd::which(program) {
            return Ok(found);
        }
        if !cmd::is_root() {
            bail!("{program} is missing: install it with `sudo apt-get install {package}`");
        }
        self.update_once()?;
        eprintln!("xtask: installing {package}");
        cmd::run(
            Command::new("apt-get")
                .args(["-qq", "install", "-y", "--no-install-recommends", package])
                .env("DEBIAN_FRONTEND", "noninteractive")
                .stdout(Stdio::null()),
        )?;
        cmd::which(program).with_context(|| format!("{package} installed, but no {program}"))
    }
}

impl VmAssets {
    /// The cached assets in `cache`, fetched first if the cache is not
    /// complete. Delete the directory to fetch a newer kernel.
    pub fn ensure(cache: &Path, apt: &mut Apt) -> Result<Self> {
        let assets = Self::in_cache(cache);
        // Written last, so that an interrupted fetch is not taken as done.
        let stamp = cache.join("complete");
        let present = [&stamp, &assets.busybox].into_iter().chain(&assets.modules);
        if !present.into_iter().all(|f| f.exists()) {
            fetch(cache, apt).context("cannot fetch the VM's kernel and busybox")?;
            fs::write(&stamp, "kernel, modules and busybox are in place\n")?;
        }
        Ok(assets.kernel_or_bzimage(cache))
    }

    fn in_cache(cache: &Path) -> Self {
        Self {
            kernel: cache.join("vmlinux"),
            modules: MODULES
                .iter()
                .map(|m| cache.join("modules").join(format!("{m}.ko")))
                .collect(),
            busybox: cache.join("busybox"),
        }
    }

    fn kernel_or_bzimage(mut self, cache: &Path) -> Self {
        if !self.kernel.exists() {
            self.kernel = cache.join("vmlinuz");
        }
        self
    }
}

/// Downloads the kernel package and busybox-static, takes the files the
/// VM needs out of them and removes the rest.
fn fetch(cache: &Path, apt: &mut Apt) -> Result<()> {
    for (program, package) in [("apt-get", "apt"), ("dpkg-deb", "dpkg"), ("xz", "xz-utils")] {
        apt.ensure_program(program, package)?;
    }
    apt.update_once()?;
    let kernel_pkg = kernel_package()?;
    eprintln!(
        "xtask: fetching {kernel_pkg} and busybox-static into {}",
        cache.display()
    );

    let work = cache.join("download");
    let _ = fs::remove_dir_all(&work);
    fs::create_dir_all(&work)?;
    fs::create_dir_all(cache.join("modules"))?;
    let mut download = Command::new("apt-get");
    if cmd::is_root() {
        // apt's sandbox user could not write here; root may.
        download.args(["-o", "APT::Sandbox::User=root"]);
    }
    download.args(["-qq", "download", &kernel_pkg, "busybox-static"]);
    cmd::run(download.current_dir(&work))?;
    let unpacked = work.join("root");
    for deb in fs::read_dir(&work)? {
        let deb = deb?.path();
        if deb.extension().is_some_and(|e| e == "deb") {
            cmd::run(Command::new("dpkg-deb").arg("-x").arg(&deb).arg(&unpacked))?;
        }
    }

    fs::copy(unpacked.join("bin/busybox"), cache.join("busybox")).context("no bin/busybox")?;
    for module in MODULES {
        let name = format!("{module}.ko");
        let found = find_file(&unpacked.join("lib/modules"), &name)?
            .with_context(|| format!("{kernel_pkg} has no {name}"))?;
        fs::copy(found, cache.join("modules").join(name))?;
    }
    let vmlinuz = find_prefixed(&unpacked.join("boot"), "vmlinuz-")?
        .with_context(|| format!("{kernel_pkg} has no boot/vmlinuz-*"))?;
    fs::copy(&vmlinuz, cache.join("vmlinuz"))?;
    match unpack_kernel(&fs::read(&vmlinuz)?) {
        Ok(elf) => fs::write(cache.join("vmlinux"), elf)?,
        Err(e) => eprintln!("xtask: warning: {e:#}; booting the slower bzImage"),
    }
    fs::remove_dir_all(&work)?;
    Ok(())
}

/// The versioned kernel package that `linux-image-amd64` depends on.
fn kernel_package() -> Result<String> {
    let deps = cmd::stdout(Command::new("apt-cache").args(["depends", "linux-image-amd64"]))?;
    deps.lines()
        .filter_map(|l| l.trim().strip_prefix("Depends: "))
        .find(|dep| dep.starts_with("linux-image-"))
        .map(str::to_string)
        .context("apt-cache names no kernel that linux-image-amd64 depends on")
}

/// The uncompressed kernel ELF from a bzImage whose payload is XZ (as
/// Debian's are): from the first XZ magic, one stream decompressed by
/// `xz`, which ignores the bytes after it.
fn unpack_kernel(bzimage: &[u8]) -> Result<Vec<u8>> {
    const XZ_MAGIC: &[u8] = b"\xfd7zXZ\x00";
    let start = bzimage
        .windows(XZ_MAGIC.len())
        .position(|w| w == XZ_MAGIC)
        .context("no XZ payload in the kernel image")?;
    let mut xz = Command::new("xz")
        .args(["--decompress", "--stdout", "--single-stream"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .context("cannot start xz")?;
    let mut stdin = xz.stdin.take().context("no stdin")?;
    let payload = bzimage[start..].to_vec();
    // Feed xz from a thread so that neither side blocks on a full pipe.
    let feeder = std::thread::spawn(move || stdin.write_all(&payload));
    let out = xz.wait_with_output()?;
    let _ = feeder.join();
    if !out.stdout.starts_with(b"\x7fELF") {
        bail!("the kernel's XZ payload is not an ELF ({})", out.status);
    }
    Ok(out.stdout)
}

/// The first file named `name` under `dir`, searched depth-first.
fn find_file(dir: &Path, name: &str) -> Result<Option<PathBuf>> {
    for entry in fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))? {
        let path = entry?.path();
        if path.is_dir() {
            if let Some(found) = find_file(&path, name)? {
                return Ok(Some(found));
            }
        } else if path.file_name().is_some_and(|n| n == name) {
            return Ok(Some(path));
        }
    }
    Ok(None)
}

fn find_prefixed(dir: &Path, prefix: &str) -> Result<Option<PathBuf>> {
    let entries = fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))?;
    for entry in entries {
        let path = entry?.path();
        if path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with(prefix))
        {
            return Ok(Some(path));
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kernel_image_without_an_xz_payload_is_refused() {
        let err = unpack_kernel(b"MZ not a kernel").unwrap_err();
        assert!(err.to_string().contains("no XZ payload"));
    }
}
