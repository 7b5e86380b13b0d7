//! The vcan pass on a host without CAN: the vcan tests, built static, run
//! in a throwaway QEMU VM whose kernel has vcan.
use crate::assets::{Apt, VmAssets};
use crate::image::{self, Contents};
use crate::qemu::Vm;
use crate::static_build;
use crate::workspace::Workspace;
use anyhow::{Result, bail};
use std::time::Instant;

pub fn run(cargo: &str, ws: &Workspace, iface: &str, test_args: &[String]) -> Result<()> {
    let started = Instant::now();
    eprintln!("xtask: vcan pass in a VM");
    let mut apt = Apt::default();
    let qemu = apt.ensure_program("qemu-system-x86_64", "qemu-system-x86")?;
    let cache = ws.vm_cache();
    std::fs::create_dir_all(&cache)?;
    let assets = VmAssets::ensure(&cache, &mut apt)?;

    let build = static_build::build(cargo, ws)?;
    let initramfs = cache.join("initramfs.cpio");
    let contents = Contents {
        build: &build,
        iface,
        test_args,
    };
    let size = image::write(&initramfs, ws, &assets, &contents)?;
    eprintln!(
        "xtask: initramfs {} ({} MiB; test binaries: {}, other binaries: {})",
        initramfs.display(),
        size.div_ceil(1 << 20),
        build.tests.len(),
        build.bins.len()
    );

    let report = Vm::from_env(size)?.run(&qemu, &assets.kernel, &initramfs)?;
    let t = &report.tests;
    eprintln!(
        "xtask: VM booted in {:.1} s, ran its tests in {:.1} s ({:.1} s for the whole vcan pass)",
        report.boot_time.as_secs_f64(),
        (report.total_time - report.boot_time).as_secs_f64(),
        started.elapsed().as_secs_f64()
    );
    println!(
        "vcan: {} passed, {} failed, {} skipped",
        t.passed, t.failed, t.ignored
    );
    if report.failed_binaries > 0 {
        bail!(
            "{} vcan test binaries failed in the VM",
            report.failed_binaries
        );
    }
    if t.passed == 0 {
        bail!("the VM ran no vcan test");
    }
    Ok(())
}
