//! Boots the VM under QEMU and follows its serial console: every line is
//! passed through, init's marker lines (vm/init.sh) end the boot and give
//! the result, and two timeouts end a boot or a test run that hangs.
use anyhow::{Context, Result, bail};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, Instant};

/// Init prints this once vcan is up and the tests start.
const READY: &str = "XTASK-VM: ready";
/// Init prints this, then `exit=N` or `setup-failed`, and powers off.
const RESULT: &str = "XTASK-VM-RESULT: ";

/// How the VM is run; see `from_env` for the defaults and their variables.
#[derive(Debug)]
pub struct Vm {
    /// QEMU accelerator: `tcg` (emulation, the default: KVM on our CI is
    /// nested and cannot boot a stock kernel) or `kvm` where it works.
    pub accel: String,
    pub memory_mib: u64,
    pub cpus: u32,
    /// From QEMU's start to init's "ready" line (measured: ~4 s).
    pub boot_timeout: Duration,
    /// From "ready" to the result line: all vcan tests together.
    pub test_timeout: Duration,
}

/// What the VM reported.
#[derive(Debug, Default)]
pub struct Report {
    /// Test binaries that failed (init's exit=N).
    pub failed_binaries: u32,
    pub boot_time: Duration,
    pub total_time: Duration,
    /// Summed from the harness's "test result:" lines.
    pub tests: TestCounts,
}

#[derive(Debug, Default, PartialEq)]
pub struct TestCounts {
    pub passed: u64,
    pub failed: u64,
    pub ignored: u64,
}

impl Vm {
    /// The settings, from the environment where set:
    /// ACCEL (tcg), VCAN_VM_MEMORY in MiB (enough for twice the
    /// initramfs plus 768 MiB, at least 1024), VCAN_VM_CPUS (2),
    /// VCAN_VM_BOOT_TIMEOUT in seconds (60), VCAN_VM_TEST_TIMEOUT in
    /// seconds (600).
    pub fn from_env(initramfs_bytes: u64) -> Result<Self> {
        let initramfs_mib = initramfs_bytes.div_ceil(1 << 20);
        let memory = (2 * initramfs_mib + 768).max(1024).next_multiple_of(256);
        Ok(Self {
            accel: std::env::var("ACCEL").unwrap_or_else(|_| "tcg".into()),
            memory_mib: env_number("VCAN_VM_MEMORY", memory)?,
            cpus: env_number("VCAN_VM_CPUS", 2)?,
            boot_timeout: Duration::from_secs(env_number("VCAN_VM_BOOT_TIMEOUT", 60)?),
            test_timeout: Duration::from_secs(env_number("VCAN_VM_TEST_TIMEOUT", 600)?),
        })
    }

    /// Boots `kernel` with `initramfs` and follows the console until init
    /// reports, QEMU exits or a timeout passes (each but the first is an
    /// error).
    pub fn run(&self, qemu: &Path, kernel: &Path, initramfs: &Path) -> Result<Report> {
        let mut command = self.command(qemu, kernel, initramfs);
        eprintln!(
            "xtask: booting the vcan VM ({}, {} MiB, {} CPU(s); boot timeout {} s, test timeout {} s)",
            self.accel,
            self.memory_mib,
            self.cpus,
            self.boot_timeout.as_secs(),
            self.test_timeout.as_secs()
        );
        let started = Instant::now();
        let mut child = command
            .spawn()
            .with_context(|| format!("cannot start `{}`", crate::cmd::display(&command)))?;
        let lines = console_lines(&mut child)?;

        let mut report = Report::default();
        let mut booted = false;
        let mut deadline = started + self.boot_timeout;
        let exit = loop {
            let line = match lines.recv_timeout(deadline.saturating_duration_since(Instant::now()))
            {
                Ok(line) => line,
                Err(RecvTimeoutError::Timeout) => {
                    kill(&mut child);
                    if booted {
                        bail!(
                            "the vcan tests in the VM did not finish within {} s \
                             (VCAN_VM_TEST_TIMEOUT); QEMU was killed",
                            self.test_timeout.as_secs()
                        );
                    }
                    bail!(
                        "the VM did not boot within {} s (VCAN_VM_BOOT_TIMEOUT): no \
                         `{READY}` line on its console; QEMU was killed",
                        self.boot_timeout.as_secs()
                    );
                }
                Err(RecvTimeoutError::Disconnected) => {
                    let status = child.wait()?;
                    bail!(
                        "QEMU ended ({status}) before the VM reported a result: the boot \
                         failed or init died (see the console output above)"
                    );
                }
            };
            println!("{line}");
            if !booted && line.contains(READY) {
                booted = true;
                report.boot_time = started.elapsed();
                deadline = Instant::now() + self.test_timeout;
            }
            report.tests.add_summary_line(&line);
            match parse_result(&line) {
                Some(Ok(failed)) => break failed,
                Some(Err(())) => {
                    kill(&mut child);
                    bail!("the VM could not set up vcan (see the setup line above)");
                }
                None => {}
            }
        };
        report.failed_binaries = exit;
        report.total_time = started.elapsed();
        wait_for_power_off(&mut child, Duration::from_secs(30));
        Ok(report)
    }

    fn command(&self, qemu: &Path, kernel: &Path, initramfs: &Path) -> Command {
        let mut qemu = Command::new(qemu);
        qemu.args(["-M", "pc", "-accel", &self.accel]);
        if self.accel == "kvm" {
            qemu.args(["-cpu", "host"]);
        }
        qemu.args(["-m", &self.memory_mib.to_string()])
            .args(["-smp", &self.cpus.to_string()])
            .args([
                "-nodefaults",
                "-nographic",
                "-serial",
                "stdio",
                "-no-reboot",
            ])
            .arg("-kernel")
            .arg(kernel)
            .arg("-initrd")
            .arg(initramfs)
            // quiet: only kernel warnings reach the console; panic=-1 with
            // -no-reboot: a panic ends QEMU at once.
            .args(["-append", "console=ttyS0 quiet panic=-1"])
            .stdin(Stdio::null())
            .stdout(Stdio::piped());
        qemu
    }
}

fn env_number<T: std::str::FromStr>(name: &str, default: T) -> Result<T> {
    match std::env::var(name) {
        Ok(value) => value
            .trim()
            .parse()
            .ok()
            .with_context(|| format!("{name}={value}: not a number")),
        Err(_) => Ok(default),
    }
}

/// The console's lines, cleaned, from a reader thread; the channel closes
/// when QEMU closes its output.
fn console_lines(child: &mut Child) -> Result<mpsc::Receiver<String>> {
    let mut stdout = BufReader::new(child.stdout.take().context("no stdout")?);
    let (send, receive) = mpsc::channel();
    std::thread::spawn(move || {
        let mut raw = Vec::new();
        while stdout.read_until(b'\n', &mut raw).is_ok_and(|n| n > 0) {
            if send.send(clean(&String::from_utf8_lossy(&raw))).is_err() {
                break;
            }
            raw.clear();
        }
    });
    Ok(receive)
}

/// A console line without its line end and terminal escape sequences
/// (the BIOS clears the screen; the test harness may colour).
fn clean(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut chars = line.chars();
    while let Some(c) = chars.next() {
        match c {
            '\x1b' => {
                // CSI: ESC [ parameters final-byte; otherwise ESC and one char.
                if chars.next() == Some('[') {
                    for c in chars.by_ref() {
                        if ('\x40'..='\x7e').contains(&c) {
                            break;
                        }
                    }
                }
            }
            '\r' | '\n' => {}
            c => out.push(c),
        }
    }
    out
}

/// init's result line: `Ok(failed binaries)` or `Err(())` for setup-failed.
fn parse_result(line: &str) -> Option<Result<u32, ()>> {
    let rest = &line[line.find(RESULT)? + RESULT.len()..];
    if rest.starts_with("setup-failed") {
        return Some(Err(()));
    }
    let digits: String = rest
        .strip_prefix("exit=")?
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    digits.parse().ok().map(Ok)
}

impl TestCounts {
    /// Adds libtest's "test result: ok. 3 passed; 0 failed; 1 ignored; ...".
    fn add_summary_line(&mut self, line: &str) {
        let Some(at) = line.find("test result: ") else {
            return;
        };
        let Some((_, counts)) = line[at..].split_once(". ") else {
            return;
        };
        for part in counts.split("; ") {
            let mut words = part.split_whitespace();
            let (Some(n), Some(what)) = (words.next(), words.next()) else {
                continue;
            };
            let Ok(n) = n.parse::<u64>() else { continue };
            match what {
                "passed" => self.passed += n,
                "failed" => self.failed += n,
                "ignored" => self.ignored += n,
                _ => {}
            }
        }
    }
}

fn kill(child: &mut Child) {
    let _ = child.kill();
    let _ = child.wait();
}

/// After the result line init powers off; give QEMU a moment to end.
fn wait_for_power_off(child: &mut Child, limit: Duration) {
    let until = Instant::now() + limit;
    while Instant::now() < until {
        if let Ok(Some(_)) = child.try_wait() {
            return;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    eprintln!("xtask: the VM reported but did not power off; QEMU was killed");
    kill(child);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn console_lines_lose_escapes_and_line_ends() {
        assert_eq!(clean("\x1bc\x1b[?7l\x1b[2J\x1b[0mSeaBIOS\r\n"), "SeaBIOS");
        assert_eq!(clean("test a ... \x1b[32mok\x1b[0m\r\n"), "test a ... ok");
    }

    #[test]
    fn the_result_line_gives_the_failed_count_or_a_setup_failure() {
        assert_eq!(parse_result("XTASK-VM-RESULT: exit=0"), Some(Ok(0)));
        assert_eq!(
            parse_result("[ 1.2] x XTASK-VM-RESULT: exit=2 "),
            Some(Ok(2))
        );
        assert_eq!(parse_result("XTASK-VM-RESULT: setup-failed"), Some(Err(())));
        assert_eq!(parse_result("XTASK-VM-RESULT: exit="), None);
        assert_eq!(parse_result("test result: ok."), None);
    }

    #[test]
    fn summary_lines_are_summed() {
        let mut counts = TestCounts::default();
        counts.add_summary_line(
            "test result: ok. 3 passed; 0 failed; 1 ignored; 0 measured; 0 filtered out; finished in 0.20s",
        );
        counts.add_summary_line("test result: FAILED. 1 passed; 2 failed; 0 ignored; 0 measured");
        counts.add_summary_line("running 3 tests");
        let expected = TestCounts {
            passed: 4,
            failed: 2,
            ignored: 1,
        };
        assert_eq!(counts, expected);
    }
}
